// StageClock: seconds and steps per stage, each stage counting only its own share of nested scopes.
#include "experiments/runtime/stage_clock.hpp"

#include <gtest/gtest.h>

using namespace stratadem;

TEST(StageClock, SummaryListsStagesInFirstSeenOrderWithShares)
{
    StageClock c;
    c.add("settle", 30.0, 1000);
    c.add("fault steps", 60.0, 5000);
    c.add("settle", 10.0, 500);
    EXPECT_EQ(c.summary(),
              "wall time by stage: settle 40 s (40%, 1500 steps); fault steps 60 s (60%, 5000 steps); 100 s in all");
}

TEST(StageClock, NestedScopeStepsCountOnceInTheInnerStage)
{
    StageClock c;
    long steps = 0;
    auto count = [&] { return steps; };
    {
        const auto outer = time_stage(c, "settle", count);
        steps += 100;
        {
            const auto inner = time_stage(c, "checkpoints", count);
            steps += 7;
        }
        steps += 3;
    }
    const std::string s = c.summary();
    EXPECT_NE(s.find("settle "), std::string::npos) << s;
    EXPECT_NE(s.find("103 steps"), std::string::npos) << s;  // 110 - the 7 of the inner scope
    EXPECT_NE(s.find("checkpoints "), std::string::npos) << s;
    EXPECT_NE(s.find("7 steps"), std::string::npos) << s;
    EXPECT_EQ(s.find("110 steps"), std::string::npos) << s;
}
