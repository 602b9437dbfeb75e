// `stratadem study error-vs-time` end to end on the tiny fault-fold section of the ensemble test
// (1500 x 800 m, coarse, 8 m of slip; about a second per member): two levels x two seeds, the report
// and the plot, resuming (a rerun runs no member), --report-only, and bad input exiting 2 with a message.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::vector<std::string> kOverrides{
    "fault_fold.width=1500", "fault_fold.height=800",    "fault_fold.settle_time=10",  "fault_fold.slip=8",
    "fault_fold.tip_x=750",  "fault_fold.frame_every=4", "fault_fold.snapshot_every=4"};

std::vector<std::string> study_args(const std::string& out, const std::vector<std::string>& extra = {})
{
    std::vector<std::string> args{"study",
                                  "error-vs-time",
                                  testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml"),
                                  "--levels",
                                  "coarse:0.5",
                                  "coarse:0.25:0.35",
                                  "--seeds",
                                  "2",
                                  "-j",
                                  "2",
                                  "--metric",
                                  "top_pregrowth_z_m@final",
                                  "--metric",
                                  "final_slip_m"};
    for (const auto& o : kOverrides) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", out});
    return args;
}

using testing::contains;
using testing::read_text_file;

std::pair<int, std::string> run(const std::vector<std::string>& args, const TempDir& tmp)
{
    return testing::run_stratadem_capture(args, tmp / "last_output.txt");
}

TEST(StudyErrorTime, RunsLevelsComparesAndResumes)
{
    TempDir tmp("stratadem-evt");
    const std::string out = tmp / "study";
    auto [s, text] = run(study_args(out), tmp);
    ASSERT_EQ(s, 0) << text;
    EXPECT_TRUE(contains(text, "recommended: ")) << text;
    const auto c = nlohmann::json::parse(read_text_file(out + "/error-vs-time.json"));
    EXPECT_EQ(c["format"], "stratadem-error-vs-time-1");
    EXPECT_EQ(c["reference"], "coarse:0.25:0.35");  // the slower level (the scene's safety filled in)
    ASSERT_EQ(c["levels"].size(), 2u);
    EXPECT_EQ(c["levels"][0]["name"], "coarse:0.5:0.35");
    for (const auto& l : c["levels"]) {
        EXPECT_EQ(l["members"], 2) << l;
        EXPECT_GT(l["mean_element_steps"].get<double>(), 0.0);
    }
    // the slower level took more steps for the same slip
    EXPECT_GT(c["levels"][1]["mean_element_steps"].get<double>(), c["levels"][0]["mean_element_steps"].get<double>());
    ASSERT_EQ(c["rows"].size(), 2u);
    const auto& z = c["rows"][0];
    EXPECT_EQ(z["slip_m"], "final");
    EXPECT_TRUE(z["scored"].get<bool>()) << z;  // two packs, two thicknesses: a spread
    EXPECT_TRUE(z["levels"][0]["error"].is_number());
    const std::string md = read_text_file(out + "/error-vs-time.md");
    EXPECT_TRUE(contains(md, "**Recommended: `")) << md;
    EXPECT_TRUE(contains(md, "| `coarse:0.25:0.35` (reference) |")) << md;
    for (const auto& [level, rate] : {std::pair{"coarse_0.5_0.35", "0.5"}, std::pair{"coarse_0.25_0.35", "0.25"}}) {
        const auto e = nlohmann::json::parse(read_text_file(out + "/levels/" + level + "/ensemble.json"));
        EXPECT_TRUE(e["complete"].get<bool>());
        // each level ran with its slip rate
        EXPECT_TRUE(contains(read_text_file(out + "/levels/" + level + "/members/seed-1/config.resolved.toml"),
                             std::string("slip_rate = ") + rate + "\n"));
    }
    if (::access("/usr/bin/python3", X_OK) == 0) {
        EXPECT_TRUE(fs::is_regular_file(out + "/figures/error_vs_time.png"))
            << read_text_file(out + "/logs/plot_error_time.txt");
    }

    // resume: a rerun runs no member; --report-only runs nothing and gives the same report
    const auto t = fs::last_write_time(out + "/levels/coarse_0.5_0.35/members/seed-1/log.txt");
    auto [s2, text2] = run(study_args(out), tmp);
    ASSERT_EQ(s2, 0) << text2;
    EXPECT_TRUE(
        contains(read_text_file(out + "/logs/coarse_0.5_0.35.txt"), "ensemble: ran 0, analysed 0, reused 2 of 2"));
    EXPECT_EQ(fs::last_write_time(out + "/levels/coarse_0.5_0.35/members/seed-1/log.txt"), t);
    auto [s3, text3] = run(study_args(out, {"--report-only", "--reference", "coarse:0.5"}), tmp);
    ASSERT_EQ(s3, 0) << text3;
    EXPECT_EQ(nlohmann::json::parse(read_text_file(out + "/error-vs-time.json"))["reference"], "coarse:0.5:0.35");

    // --ensemble LEVEL=DIR: the levels read from elsewhere, one an ensemble folder, one kept as
    // docs/ensembles/data keeps them (ensemble.json and seed-K/log.txt): the same comparison
    const fs::path kept = tmp / "kept";
    fs::create_directories(kept);
    fs::copy_file(out + "/levels/coarse_0.5_0.35/ensemble.json", kept / "ensemble.json");
    for (const char* seed : {"seed-1", "seed-2"}) {
        fs::create_directories(kept / seed);
        fs::copy_file(out + "/levels/coarse_0.5_0.35/members/" + seed + "/log.txt", kept / seed / "log.txt");
    }
    const std::string out2 = tmp / "study2";
    auto [s4, text4] =
        run(study_args(out2, {"--report-only", "--reference", "coarse:0.5", "--ensemble", "coarse:0.5=" + kept.string(),
                              "--ensemble", "coarse:0.25:0.35=" + out + "/levels/coarse_0.25_0.35"}),
            tmp);
    ASSERT_EQ(s4, 0) << text4;
    auto c3 = nlohmann::json::parse(read_text_file(out + "/error-vs-time.json"));
    auto c4 = nlohmann::json::parse(read_text_file(out2 + "/error-vs-time.json"));
    EXPECT_EQ(c4["rows"], c3["rows"]);
    EXPECT_EQ(c4["levels"], c3["levels"]);  // the wall times too: both members read in either layout
    EXPECT_FALSE(fs::exists(out2 + "/levels/coarse_0.5_0.35"));
}

// A level may also set the critical-step estimate and the growth settle; one written with the scene's own
// values is the plain level (its name and folder), one with other values names them and runs with them.
TEST(StudyErrorTime, LevelsSetTheEstimateAndTheGrowthSettle)
{
    TempDir tmp("stratadem-evt");
    const std::string out = tmp / "study";
    std::vector<std::string> args{"study",
                                  "error-vs-time",
                                  testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml"),
                                  "--levels",
                                  "coarse:0.5:0.35:global:20",
                                  "coarse:0.5:0.35:local:2",
                                  "--seeds",
                                  "1",
                                  "--metric",
                                  "final_slip_m"};
    for (const auto& o : kOverrides) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), {"--out", out});
    auto [s, text] = run(args, tmp);
    ASSERT_EQ(s, 0) << text;
    const auto c = nlohmann::json::parse(read_text_file(out + "/error-vs-time.json"));
    ASSERT_EQ(c["levels"].size(), 2u);
    EXPECT_EQ(c["levels"][0]["name"], "coarse:0.5:0.35");
    EXPECT_EQ(c["levels"][1]["name"], "coarse:0.5:0.35:local:2");
    EXPECT_EQ(c["levels"][1]["estimate"], "local");
    EXPECT_EQ(c["levels"][1]["growth_settle_s"], 2.0);
    EXPECT_EQ(c["reference"], "coarse:0.5:0.35");  // the global estimate and the longer settle
    const std::string plain = read_text_file(out + "/levels/coarse_0.5_0.35/members/seed-1/config.resolved.toml");
    const std::string fast =
        read_text_file(out + "/levels/coarse_0.5_0.35_local_2/members/seed-1/config.resolved.toml");
    EXPECT_FALSE(contains(plain, "estimate = \"local\"")) << plain;
    EXPECT_TRUE(contains(fast, "estimate = \"local\"\n")) << fast;
    EXPECT_TRUE(contains(fast, "deposit_settle_time = 2.0\n")) << fast;
    EXPECT_TRUE(contains(plain, "deposit_settle_time = 20.0\n")) << plain;
}

TEST(StudyErrorTime, BadInputExitsTwo)
{
    TempDir tmp("stratadem-evt");
    const std::string out = tmp / "study";
    const std::string scene = testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"study", "error-vs-time", scene, "--levels", "coarse:abc", "coarse:0.25", "--out", out},
         "slip rate (m/s) 'abc'"},
        {{"study", "error-vs-time", scene, "--levels", "huge:0.5", "coarse:0.25", "--out", out},
         "coarse, medium or paper"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5:1.5", "coarse:0.25", "--out", out}, "(0, 1]"},
        {{"study", "error-vs-time", scene, "--levels", "coarse", "coarse:0.25", "--out", out},
         "RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]]"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5:0.35:fast", "coarse:0.25", "--out", out},
         "estimate 'fast' must be global or local"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5:0.35:local:-1", "coarse:0.25", "--out", out},
         "growth settle (s) '-1' must be a number >= 0"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--set", "time.estimate=local",
          "--out", out},
         "time.estimate is set by each level"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.25", "--out", out}, "at least 2 levels"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.25", "coarse:0.25:0.35", "--out", out}, "given twice"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--reference", "medium:0.25",
          "--out", out},
         "not one of --levels"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--set", "time.safety=0.2", "--out",
          out},
         "set by each level"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--metric", "nope@500", "--out",
          out},
         "--metric 'nope@500'"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--set", "fault_fold.dip=-5",
          "--out", out},
         "fault_fold.dip"},
        {{"study", "error-vs-time", tmp / "missing.toml", "--levels", "coarse:0.5", "coarse:0.25", "--out", out},
         "not found"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--seeds", "0", "--out", out},
         "--seeds must be at least 1"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--ensemble", "coarse:0.5=" + out,
          "--out", out},
         "needs --report-only"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--report-only", "--ensemble",
          "medium:0.5=" + out, "--out", out},
         "its level is not one of --levels"},
        {{"study", "error-vs-time", scene, "--levels", "coarse:0.5", "coarse:0.25", "--report-only", "--ensemble",
          "coarse:0.5", "--out", out},
         "expected LEVEL=DIR"},
    };
    for (const auto& [args, fragment] : cases) {
        auto [s, text] = run(args, tmp);
        EXPECT_EQ(s, 2) << text;
        EXPECT_TRUE(contains(text, fragment)) << "missing '" << fragment << "' in: " << text;
        EXPECT_FALSE(fs::exists(out)) << "a study folder was created for bad input: " << text;
    }
}

}  // namespace
}  // namespace stratadem
