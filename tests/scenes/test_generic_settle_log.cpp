// A generic scene's log says whether its settle ended early (quasi-static) or ran to its bound.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <string>

namespace stratadem {
namespace {

std::string settle_log(const std::string& max_speed, testing::TempDir& tmp, const std::string& name)
{
    const std::string out = tmp / name, log = tmp / (name + ".txt");
    const int status = testing::run_stratadem({"run", testing::source_path("experiments/verify/settling_column.toml"),
                                               "--set", "stages.settle_time=1", "--set",
                                               "stages.settle_max_speed=" + max_speed, "--out", out, "--quiet"},
                                              log);
    EXPECT_EQ(status, 0) << testing::read_text_file(log);
    return testing::read_text_file(out + "/log.txt");
}

TEST(GenericSettleLog, SaysWhetherTheSettleEndedEarlyOrRanToItsBound)
{
    testing::TempDir tmp("stratadem-settle-log");
    // every disc is slower than 1000 m/s at once: the settle ends after its first chunk of steps
    const std::string early = settle_log("1000", tmp, "early");
    EXPECT_TRUE(testing::contains(early, "settle: ended early, quasi-static (all speeds < 1000 m/s) after ")) << early;
    EXPECT_FALSE(testing::contains(early, "ran to its bound")) << early;
    // a falling column is not at rest after 1 s
    const std::string bound = settle_log("0.01", tmp, "bound");
    EXPECT_TRUE(testing::contains(bound, "settle: ran to its bound of 1 s, not quasi-static: ")) << bound;
    EXPECT_TRUE(testing::contains(bound, "free particles still faster than 0.01 m/s")) << bound;
}

}  // namespace
}  // namespace stratadem
