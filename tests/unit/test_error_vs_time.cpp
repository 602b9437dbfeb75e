// The comparison behind `stratadem study error-vs-time` (repro/error_vs_time.*) on hand-made ensembles
// with known errors: errors, allowances, scores, the verdicts and the recommendation, the tolerance,
// missing values, unscored rows, the default reference, metric parsing and the "done:" line.
#include "repro/error_vs_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace stratadem {
namespace {

using nlohmann::json;

json stat(double n, double mean, double sd)
{
    return {{"n", n}, {"mean", mean}, {"sd", sd}};
}

//! An ensemble.json with one entry metric at 500 m and one summary metric.
json ensemble(const json& dip, const json& breach)
{
    return {{"at_slip", json::array({{{"slip_m", 500.0}, {"metrics", {{"max_limb_dip_p95_deg", dip}}}}})},
            {"summary", {{"breach_slip_m", breach}}},
            {"complete", true}};
}

ErrorLevel level(const std::string& name, const std::string& res, double rate, double safety, const json& e,
                 double wall)
{
    ErrorLevel l;
    l.name = name;
    l.resolution = res;
    l.slip_rate = rate;
    l.safety = safety;
    l.ensemble = e;
    l.wall_s = {wall, wall};
    l.element_steps = {1e6, 1e6};
    return l;
}

const std::vector<ErrorMetric> kMetrics{{"max_limb_dip_p95_deg", 500}, {"breach_slip_m", -1}};

std::vector<ErrorLevel> three_levels()
{
    return {level("ref", "coarse", 0.125, 0.2, ensemble(stat(3, 10, 2), stat(3, 400, 50)), 100),
            // errors +1 deg (0.5 sd) and -25 m (0.5 sd): within, score 0.5
            level("good", "coarse", 0.25, 0.35, ensemble(stat(3, 11, 1), stat(3, 375, 40)), 40),
            // errors +5 deg (2.5 sd) and +100 m (2 sd): outside, score (2.5 + 2) / 2
            level("fast", "coarse", 0.5, 0.35, ensemble(stat(3, 15, 1), stat(3, 500, 40)), 20)};
}

TEST(ErrorVsTime, ErrorsScoresAndRecommendation)
{
    const json c = compare_error_levels(three_levels(), 0, kMetrics, {});
    EXPECT_EQ(c["format"], "stratadem-error-vs-time-1");
    EXPECT_EQ(c["reference"], "ref");
    ASSERT_EQ(c["rows"].size(), 2u);
    const json& dip = c["rows"][0];
    EXPECT_EQ(dip["slip_m"], 500.0);
    EXPECT_EQ(dip["unit"], "deg");
    EXPECT_TRUE(dip["scored"].get<bool>());
    EXPECT_DOUBLE_EQ(dip["allowance"].get<double>(), 2.0);
    EXPECT_DOUBLE_EQ(dip["levels"][1]["error"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(dip["levels"][1]["error_over_allowance"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(dip["levels"][1]["error_se"].get<double>(), std::sqrt(1.0 / 3 + 4.0 / 3));
    EXPECT_DOUBLE_EQ(dip["levels"][2]["error"].get<double>(), 5.0);
    EXPECT_FALSE(dip["levels"][2]["within"].get<bool>());
    EXPECT_EQ(c["rows"][1]["slip_m"], "summary");
    EXPECT_DOUBLE_EQ(c["rows"][1]["levels"][1]["error"].get<double>(), -25.0);

    const json& lv = c["levels"];
    EXPECT_TRUE(lv[0]["reference"].get<bool>());
    EXPECT_DOUBLE_EQ(lv[1]["score"].get<double>(), 0.5);
    EXPECT_TRUE(lv[1]["within"].get<bool>());
    EXPECT_EQ(lv[1]["rows_within"], 2);
    EXPECT_DOUBLE_EQ(lv[2]["score"].get<double>(), 2.25);  // the median of two rows
    EXPECT_DOUBLE_EQ(lv[2]["rms"].get<double>(), std::sqrt((6.25 + 4.0) / 2));
    EXPECT_FALSE(lv[2]["within"].get<bool>());
    EXPECT_EQ(lv[2]["rows_within"], 0);
    EXPECT_DOUBLE_EQ(lv[1]["speedup_vs_reference"].get<double>(), 2.5);
    EXPECT_DOUBLE_EQ(lv[2]["mean_wall_s"].get<double>(), 20.0);

    // the cheapest level within: "good" (the faster "fast" is outside)
    EXPECT_EQ(c["recommendation"]["level"], "good");
    EXPECT_FALSE(c["recommendation"]["is_reference"].get<bool>());
    const std::string md = error_vs_time_markdown(c);
    EXPECT_NE(md.find("**Recommended: `good`**"), std::string::npos) << md;
    EXPECT_NE(md.find("| max_limb_dip_p95_deg | 500 | deg | 10 ± 2 (3) | +1 (0.50) | +5 (2.50) |"), std::string::npos)
        << md;
}

TEST(ErrorVsTime, ToleranceWidensTheAllowance)
{
    ErrorStudyCriteria crit;
    crit.tolerance = 0.5;  // 5 deg of the 10 deg dip, 200 m of the 400 m breach slip
    const json c = compare_error_levels(three_levels(), 0, kMetrics, crit);
    EXPECT_DOUBLE_EQ(c["rows"][0]["allowance"].get<double>(), 5.0);
    EXPECT_DOUBLE_EQ(c["levels"][2]["score"].get<double>(), 0.75);
    EXPECT_EQ(c["recommendation"]["level"], "fast");
    ErrorStudyCriteria two_sd;
    two_sd.noise_factor = 2;
    EXPECT_DOUBLE_EQ(compare_error_levels(three_levels(), 0, kMetrics, two_sd)["rows"][0]["allowance"].get<double>(),
                     4.0);
}

TEST(ErrorVsTime, MissingValuesAndUnscoredRows)
{
    auto levels = three_levels();
    // "good" never breaches: a scored row without a value makes it fail
    levels[1].ensemble["summary"]["breach_slip_m"] = stat(0, NAN, NAN);
    levels[1].ensemble["summary"]["breach_slip_m"]["mean"] = nullptr;
    json c = compare_error_levels(levels, 0, kMetrics, {});
    EXPECT_TRUE(c["levels"][1]["score"].is_null());  // the median of 0.5 and infinity
    EXPECT_TRUE(c["levels"][1]["rms"].is_null());
    EXPECT_EQ(c["levels"][1]["rows_missing"], 1);
    EXPECT_TRUE(c["levels"][1]["missing"].get<bool>());
    EXPECT_FALSE(c["levels"][1]["within"].get<bool>());
    EXPECT_EQ(c["recommendation"]["level"], "ref");
    EXPECT_TRUE(c["recommendation"]["is_reference"].get<bool>());

    // a reference with one value, or no spread, scores nothing in that row
    levels = three_levels();
    levels[0].ensemble["summary"]["breach_slip_m"] = stat(1, 400, NAN);
    levels[0].ensemble["at_slip"][0]["metrics"]["max_limb_dip_p95_deg"] = stat(3, 10, 0);
    c = compare_error_levels(levels, 0, kMetrics, {});
    EXPECT_FALSE(c["rows"][0]["scored"].get<bool>());
    EXPECT_FALSE(c["rows"][1]["scored"].get<bool>());
    EXPECT_EQ(c["levels"][1]["rows_scored"], 0);
    EXPECT_FALSE(c["levels"][1]["within"].get<bool>());
    // ... unless a tolerance gives it an allowance
    ErrorStudyCriteria crit;
    crit.tolerance = 0.1;
    c = compare_error_levels(levels, 0, kMetrics, crit);
    EXPECT_TRUE(c["rows"][0]["scored"].get<bool>());
    EXPECT_FALSE(c["rows"][1]["scored"].get<bool>());  // n = 1
    EXPECT_DOUBLE_EQ(c["levels"][1]["score"].get<double>(), 1.0);
    EXPECT_THROW(compare_error_levels(levels, 3, kMetrics, {}), std::invalid_argument);
}

TEST(ErrorVsTime, ScoreIsTheMedianSoOneRowWithATinyReferenceSdDoesNotDecide)
{
    auto levels = three_levels();
    // a third row whose reference sd is tiny (3 seeds that happen to agree): "good" is 10 sds off there
    levels[0].ensemble["at_slip"][0]["metrics"]["growth1_t_max_ratio"] = stat(3, 0.92, 0.005);
    levels[1].ensemble["at_slip"][0]["metrics"]["growth1_t_max_ratio"] = stat(3, 0.97, 0.02);
    levels[2].ensemble["at_slip"][0]["metrics"]["growth1_t_max_ratio"] = stat(3, 0.92, 0.02);
    auto metrics = kMetrics;
    metrics.push_back({"growth1_t_max_ratio", 500});
    const json c = compare_error_levels(levels, 0, metrics, {});
    EXPECT_NEAR(c["rows"][2]["levels"][1]["error_over_allowance"].get<double>(), 10.0, 1e-9);
    EXPECT_DOUBLE_EQ(c["levels"][1]["score"].get<double>(), 0.5);  // median of 0.5, 0.5, 10
    EXPECT_NEAR(c["levels"][1]["rms"].get<double>(), std::sqrt((0.25 + 0.25 + 100) / 3), 1e-9);
    EXPECT_TRUE(c["levels"][1]["within"].get<bool>());
    EXPECT_EQ(c["levels"][1]["rows_within"], 2);
    EXPECT_EQ(c["recommendation"]["level"], "good");
}

TEST(ErrorVsTime, DefaultReferenceIsFinestSlowestSmallestSafety)
{
    const json e;
    std::vector<ErrorLevel> l{level("a", "coarse", 0.125, 0.2, e, 1), level("b", "medium", 0.25, 0.35, e, 1),
                              level("c", "medium", 0.25, 0.2, e, 1), level("d", "medium", 0.5, 0.1, e, 1)};
    EXPECT_EQ(default_reference_level(l), 2u);
    l.push_back(level("e", "paper", 1.0, 0.35, e, 1));
    EXPECT_EQ(default_reference_level(l), 4u);
}

TEST(ErrorVsTime, MetricNames)
{
    const ErrorMetric a = parse_error_metric("max_tanh_width_m@750");
    EXPECT_EQ(a.key, "max_tanh_width_m");
    EXPECT_DOUBLE_EQ(a.slip_m, 750.0);
    EXPECT_FALSE(a.final);
    EXPECT_TRUE(parse_error_metric("tip_height_m@final").final);
    EXPECT_LT(parse_error_metric("breach_slip_m").slip_m, 0.0);
    for (const char* bad : {"no_such_metric", "breach_slip_m@500", "max_tanh_width_m", "max_tanh_width_m@",
                            "max_tanh_width_m@-5", "max_tanh_width_m@5x"})
        EXPECT_THROW(parse_error_metric(bad), std::invalid_argument) << bad;
    const auto d = default_error_metrics({250, 500});
    EXPECT_EQ(d.front().slip_m, 250.0);
    EXPECT_EQ(d.back().key, "max_anticline_width_after_breach_m");
}

TEST(ErrorVsTime, DoneLine)
{
    const std::string path = testing::TempDir() + "/evt_log.txt";
    std::ofstream(path) << "scene: x\ndone: slip 500 m, 3000 elements, 10 of 20 bonds broken, 40000 steps, wall time "
                           "01:02:03\n";
    double wall = 0, work = 0;
    ASSERT_TRUE(parse_done_line(path, wall, work));
    EXPECT_DOUBLE_EQ(wall, 3723.0);
    EXPECT_DOUBLE_EQ(work, 1.2e8);
    std::ofstream(path) << "scene: x\n[fault] 10 / 500 m\n";
    EXPECT_FALSE(parse_done_line(path, wall, work));
    EXPECT_FALSE(parse_done_line(path + ".missing", wall, work));
    std::remove(path.c_str());
}

}  // namespace
}  // namespace stratadem
