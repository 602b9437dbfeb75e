// trishear.json (repro/trishear_fit.*): what trishear_document writes, read_trishear_file reads back (the
// keys are spelled once for both); the target slips a run is fitted at (plan_trishear_targets): a target
// beyond the run's last snapshot by more than 12.5 m is skipped, two targets of one snapshot are fitted
// once; fit_run_trishear refuses a run with no target left, naming the last snapshot's slip.
#include "repro/trishear_fit.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

using namespace stratadem;
using nlohmann::json;

namespace {

//! A fit with every field the reader takes set to a value of its own.
TrishearFit fake_fit(double target, double slip, double ps)
{
    TrishearFit f;
    f.target_slip_m = target;
    f.slip_m = slip;
    f.layers = {0, 1};
    f.dem = {{{0, 100}, {10, 100}, {20, 101}}, {{0, 200}, {10, 200}, {20, 201}}};
    f.restored = f.dem;
    f.modelled = f.dem;
    f.options.tip_x = TrishearAxis::range(1800, 3400, 5);
    f.options.tip_y = TrishearAxis::range(0, 2770, 5);
    f.options.slip = TrishearAxis::range(0.8 * slip, 1.2 * slip, 3);
    TrishearInversionResult& r = f.result;
    r.best.tip_x = 3125;
    r.best.tip_y = 0;
    r.best.dip_deg = 68.5;
    r.best.apical_deg = 55.25;
    r.best.ps = ps;
    r.best.slip = 1.1 * slip;
    r.best_final_tip = {2950, 480};
    r.misfit = 3.75;
    r.evaluations = 1234;
    r.ps = {ps - 0.5, ps + 0.75};
    r.apical_deg = {50, 70};
    r.dip_deg = {66, 71};
    r.slip = {0.9 * slip, 1.2 * slip};
    f.zone_edges = {Eigen::Vector2d(2500, 2770), Eigen::Vector2d(3100, 2770)};
    return f;
}

TEST(TrishearFile, WhatTheWriterWritesTheReaderReads)
{
    stratadem::testing::TempDir tmp("stratadem-trishear-file");
    const json doc = trishear_document("/runs/x", true, {fake_fit(250, 250.02, 2.5), fake_fit(510, 500.01, 3.0)});
    EXPECT_EQ(doc["format"], "stratadem-trishear-1");
    EXPECT_EQ(doc["run_dir"], "/runs/x");
    EXPECT_EQ(doc["fix_dip"], true);
    std::ofstream(tmp / "trishear.json") << doc.dump(1) << "\n";
    const std::vector<TrishearFitSummary> s = read_trishear_file(tmp / "trishear.json");
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0].target_slip_m, 250.0);
    EXPECT_EQ(s[0].slip_m, 250.02);
    EXPECT_EQ(s[0].ps, 2.5);
    EXPECT_EQ(s[0].apical_deg, 55.25);
    EXPECT_EQ(s[0].dip_deg, 68.5);
    EXPECT_DOUBLE_EQ(s[0].trishear_slip_m, 1.1 * 250.02);
    EXPECT_EQ(s[0].misfit_m, 3.75);
    EXPECT_EQ(s[0].ps_spread.min, 2.0);
    EXPECT_EQ(s[0].ps_spread.max, 3.25);
    EXPECT_EQ(s[0].apical_spread.min, 50.0);
    EXPECT_EQ(s[0].apical_spread.max, 70.0);
    EXPECT_EQ(s[0].dip_spread.min, 66.0);
    EXPECT_EQ(s[0].dip_spread.max, 71.0);
    EXPECT_EQ(s[1].target_slip_m, 510.0);
    EXPECT_EQ(s[1].slip_m, 500.01);
    EXPECT_EQ(s[1].ps, 3.0);
    // the figure script's keys are there too
    for (const char* k :
         {"target_slip_m", "slip_m", "layers", "best", "misfit_m", "spread", "search", "zone_edges", "horizons"})
        EXPECT_TRUE(doc["fits"][0].contains(k)) << k;
    EXPECT_EQ(doc["fits"][0]["horizons"][1]["layer"], 1);
    EXPECT_TRUE(doc["fits"][0]["horizons"][0].contains("modelled"));
}

TEST(TrishearFile, MissingNumbersReadAsNaNAndOtherFilesAreRefused)
{
    json doc = trishear_document("/runs/x", false, {fake_fit(250, 250, 2)});
    doc["fits"][0]["best"].erase("ps");
    doc["fits"][0]["misfit_m"] = nullptr;  // NaN is written as null
    doc["fits"][0]["spread"]["apical_deg"] = "wide";
    const TrishearFitSummary s = trishear_summaries_from_json(doc).at(0);
    EXPECT_TRUE(std::isnan(s.ps));
    EXPECT_TRUE(std::isnan(s.misfit_m));
    EXPECT_TRUE(std::isnan(s.apical_spread.min) && std::isnan(s.apical_spread.max));
    EXPECT_EQ(s.apical_deg, 55.25);
    EXPECT_TRUE(trishear_summaries_from_json(trishear_document("/r", false, {})).empty());
    EXPECT_THROW(trishear_summaries_from_json(json::array()), std::invalid_argument);
    EXPECT_THROW(trishear_summaries_from_json({{"format", "stratadem-metrics-1"}, {"fits", json::array()}}),
                 std::invalid_argument);
    EXPECT_THROW(trishear_summaries_from_json({{"format", "stratadem-trishear-1"}}), std::invalid_argument);
    EXPECT_THROW(read_trishear_file("/nonexistent/trishear.json"), std::exception);
}

//! Entries at these slips; those in `snapshots` have one horizon profile.
RunMetrics run_with(const std::vector<double>& slips, const std::vector<double>& snapshots)
{
    RunMetrics m;
    for (const double s : slips) {
        MetricsEntry e;
        e.slip_m = s;
        for (const double t : snapshots)
            if (t == s) {
                HorizonRecord h;
                h.profile = HorizonProfile{};
                e.horizons.push_back(h);
                e.snapshot = true;
            }
        m.entries.push_back(e);
    }
    return m;
}

TEST(TrishearTargets, BeyondTheRunSkippedSameSnapshotFittedOnce)
{
    const RunMetrics m = run_with({0, 100, 250, 400, 500, 525}, {0, 250, 500});  // 525: a frame, no profiles
    const TrishearTargets t = plan_trishear_targets(m, {250, 255, 510, 512.5, 512.51, 750, 10, 240});
    EXPECT_EQ(t.last_snapshot_slip_m, 500.0);
    EXPECT_EQ(t.fitted, (std::vector<double>{250, 510}));
    ASSERT_EQ(t.notes.size(), 6u);
    EXPECT_EQ(t.notes[0], "target 255 m maps to the same snapshot entry (slip 250 m) as target 250 m: fitted once");
    EXPECT_EQ(t.notes[1], "target 512.5 m maps to the same snapshot entry (slip 500 m) as target 510 m: fitted once");
    EXPECT_EQ(t.notes[2], "target 512.51 m is beyond the run: its last snapshot entry is at 500 m of slip, more than "
                          "12.5 m short of it: skipped");
    EXPECT_EQ(t.notes[3].rfind("target 750 m is beyond the run", 0), 0u) << t.notes[3];
    EXPECT_EQ(t.notes[4], "target 10 m: the snapshot entry nearest it has no slip: skipped");
    EXPECT_EQ(t.notes[5], "target 240 m maps to the same snapshot entry (slip 250 m) as target 250 m: fitted once");
    // no profiles at all
    const TrishearTargets none = plan_trishear_targets(run_with({0, 250}, {}), {250});
    EXPECT_TRUE(none.fitted.empty());
    EXPECT_TRUE(std::isnan(none.last_snapshot_slip_m));
    EXPECT_EQ(none.notes.size(), 1u);
}

TEST(TrishearTargets, NoTargetLeftIsBadInputNamingTheLastSnapshot)
{
    stratadem::testing::TempDir tmp("stratadem-trishear-plan");
    write_metrics_file(tmp / "metrics.json", run_with({0, 100, 200}, {0, 200}));
    TrishearRunRequest r;
    r.run_dir = tmp.path().string();
    std::vector<std::string> notes;
    r.note = [&](const std::string& n) { notes.push_back(n); };
    try {
        fit_run_trishear(r);  // the defaults 250, 500, 750 m: all beyond 200 + 12.5 m
        FAIL() << "no exception";
    } catch (const TrishearInputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("no target slip to fit (asked: 250 m, 500 m, 750 m)"), std::string::npos) << what;
        EXPECT_NE(what.find("the run's last snapshot entry is at 200 m of slip"), std::string::npos) << what;
    }
    EXPECT_EQ(notes.size(), 3u);
    EXPECT_FALSE(std::filesystem::exists(tmp / "trishear.json"));
    r.run_dir = tmp / "missing";
    EXPECT_THROW(fit_run_trishear(r), TrishearInputError);
}

}  // namespace
