// Progress lines: the ETA of a batch of equal jobs (the ensemble), the ETA at a steady rate, and what a line says.
#include "experiments/runtime/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace stratadem;

TEST(Eta, QueuedJobsFillTheSlotsInTurn)
{
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {}, 4, 2), 200);  // two rounds of two
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {}, 3, 2), 200);  // the third waits for a slot
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {}, 1, 3), 100);
}

TEST(Eta, RunningJobsCountWhatTheyHaveLeft)
{
    // slots free at 70 and 20 s; the three queued ones start at 20, 70 and 120 s
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {30, 80}, 3, 2), 220);
    // a job older than the mean is taken to end now, not to have negative time left
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {150}, 0, 1), 0);
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {150, 10}, 1, 2), 100);
    // the ETA counts down while the running jobs age (the naive elapsed / done * left grew instead)
    EXPECT_GT(eta_of_equal_jobs(100, {10, 10}, 6, 2), eta_of_equal_jobs(100, {60, 60}, 6, 2));
}

TEST(Eta, UnknownWithoutAMeanAndZeroWithNothingLeft)
{
    EXPECT_TRUE(std::isnan(eta_of_equal_jobs(NAN, {10}, 2, 2)));
    EXPECT_TRUE(std::isnan(eta_of_equal_jobs(0, {}, 2, 2)));
    EXPECT_DOUBLE_EQ(eta_of_equal_jobs(100, {}, 0, 2), 0);
}

TEST(Eta, ASteadyRateCountsFromWhereTheStageStarted)
{
    EXPECT_DOUBLE_EQ(eta_at_steady_rate(10, 0, 25, 100), 30);
    // resumed at 60: 10 s did 10 units, so 30 left take 30 s (not 10 s x 30 / 70 as from zero)
    EXPECT_DOUBLE_EQ(eta_at_steady_rate(10, 60, 70, 100), 30);
    EXPECT_DOUBLE_EQ(eta_at_steady_rate(10, 60, 100, 100), 0);
    EXPECT_TRUE(std::isnan(eta_at_steady_rate(10, 60, 60, 100)));  // no progress yet
    EXPECT_TRUE(std::isnan(eta_at_steady_rate(NAN, 0, 1, 100)));
}

namespace {
std::string printed(std::FILE* f)
{
    std::fflush(f);
    std::rewind(f);
    std::string s;
    char buf[512];
    while (std::fgets(buf, sizeof buf, f)) s += buf;
    return s;
}
}  // namespace

TEST(ProgressLine, NamesTheModelStateAndTheRunEtaOnceTheRunIsKnown)
{
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    Progress p(1e-9, f);
    const auto state = [] {
        ProgressState s;
        s.max_speed = 12.3;
        s.bonds_broken = 260;
        s.bonds_total = 4381;
        return s;
    };
    p.update("settle", 1, 100, "s", 100, state, true);
    const std::string settle = printed(f);
    EXPECT_NE(settle.find("[settle] 1 / 100 s"), std::string::npos) << settle;
    EXPECT_NE(settle.find("max speed 12.3 m/s"), std::string::npos) << settle;
    EXPECT_NE(settle.find("260 of 4381 bonds broken"), std::string::npos) << settle;
    EXPECT_NE(settle.find(", ETA "), std::string::npos) << settle;
    EXPECT_EQ(settle.find("run ETA"), std::string::npos) << settle;

    p.set_run_progress(500, 1500);
    p.update("fault", 500, 1500, "m slip", 200, {}, true);
    const std::string fault = printed(f);
    EXPECT_NE(fault.find("stage ETA"), std::string::npos) << fault;
    EXPECT_NE(fault.find("run ETA"), std::string::npos) << fault;
    EXPECT_EQ(fault.rfind("max speed"), settle.find("max speed")) << "no state given: none printed";
    std::fclose(f);
}

TEST(ProgressLine, ReadsTheModelStateOnlyWhenItPrints)
{
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    Progress p(3600, f);  // the first line is an hour away
    int reads = 0;
    const auto state = [&reads] {
        ++reads;
        return ProgressState{};
    };
    for (int k = 0; k < 5; ++k) p.update("run", k, 10, "s", 100 * k, state);
    EXPECT_EQ(reads, 0);
    EXPECT_TRUE(printed(f).empty());
    p.update("run", 5, 10, "s", 500, state, true);
    EXPECT_EQ(reads, 1);
    std::fclose(f);
}
