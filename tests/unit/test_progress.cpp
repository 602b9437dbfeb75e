// The ETA of a batch of equal jobs run a few at a time (the ensemble's progress lines).
#include "experiments/runtime/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
