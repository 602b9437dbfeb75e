// metrics.json (repro/metrics_file.*): a typed run written and read back is the same run; what the writer
// leaves out and writes as null; every quantity the ensemble tables (repro/ensemble.*) take from a member
// survives the file; the run summary over typed entries (repro/run_summary.*).
#include "repro/ensemble.hpp"
#include "repro/metrics_file.hpp"
#include "repro/run_summary.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

using namespace stratadem;
using nlohmann::json;

namespace {

//! A horizon with every field set (finite, none at its default).
HorizonRecord horizon(int layer, int package, double scale)
{
    HorizonRecord h;
    h.layer = layer;
    h.package = package;
    h.merged_layers = {layer + 10};
    h.z_ref_m = 100.0 * layer + 50;
    h.limb_dip_p95_deg = 10 * scale;
    h.limb_dip_max_deg = 12 * scale;
    h.limb_dip_mean_deg = 7 * scale;
    h.width_m = 300 * scale;
    h.widths_m = {{2.0, 400 * scale}, {3.0, 300 * scale}, {5.0, 150 * scale}};
    TanhFit fit;
    fit.x_c = 3100;
    fit.w = 120;
    fit.amplitude = 80;
    fit.slope = 0.01;
    fit.rms = 3;
    fit.limb_dip_deg = 25 * scale;
    fit.widths = {{3.0, 250 * scale}};
    fit.width_m = 250 * scale;
    fit.significant = true;
    h.tanh_fit = fit;
    h.offset = true;
    h.regional_dip_deg = 0.5;
    h.limb_x_m = 3150;
    h.zone_m = std::array<double, 2>{3000, 3300};
    h.jumped = true;
    h.disconnected = true;
    h.ends_apart = true;
    h.components = 2;
    h.bonds = LayerBonds{40, 5, 3, 2};
    h.jump_m = 60;
    h.split_x_m = 3125;
    h.throw_m = 55 * scale;
    h.z_fault_fw_m = 450;
    h.z_fault_hw_m = 395;
    h.hw_fault_dip_deg = -4 * scale;
    h.syncline_width_m = 200;
    h.anticline_width_m = 180;
    h.profile = HorizonProfile{5.5, 11.0, 3, {1.25, 2.5, metrics_nan}, {1.5, 2.75, 3.0}, {0.01, -0.02, 0.03}};
    return h;
}

GrowthMetrics growth(int package)
{
    GrowthMetrics g;
    g.package = package;
    g.fault_x = 3200;
    g.fault_from_pregrowth = true;
    g.t_ff = 100;
    g.t_min = 60;
    g.t_max = 140;
    g.t_min_ratio = 0.6;
    g.t_max_ratio = 1.4;
    g.t_hw = 120;
    g.t_fw = 90;
    g.expansion_index = 1.33;
    return g;
}

WideningFit widening(double slope)
{
    WideningFit w;
    w.n = 4;
    w.slope = slope;
    w.intercept = 20;
    w.r = 0.9;
    w.widens_upward = true;
    return w;
}

//! An entry with every field set; the top pregrowth horizon is layer 1.
MetricsEntry entry(double slip)
{
    MetricsEntry e;
    e.slip_m = slip;
    e.file = "snapshots/snap_0001.h5";
    e.snapshot = true;
    e.top_pregrowth_layer = 1;
    e.top_pregrowth_offset = true;
    e.tip_height_m = 400;
    e.tip_height_envelope_m = 420;
    e.tip_layer = 1;
    e.highest_offset_height_m = 450;
    e.highest_offset_layer = 1;
    e.highest_offset_growth_layer = 2;
    e.widening = widening(0.3);
    e.widening_fit = widening(0.2);
    e.max_syncline_width_m = 500;
    e.max_anticline_width_m = 450;
    e.bond_band.available = true;
    e.bond_band.broken = 30;
    e.bond_band.band_size = 12;
    e.bond_band.x = 3300;
    e.bond_band.y = 380;
    e.bond_band.top_depth = 20;
    e.bond_band.at_top = true;
    e.horizons = {horizon(0, 0, 1.0), horizon(1, 0, 2.0), horizon(2, 1, 0.5), horizon(3, 2, 0.25)};
    e.growth = {growth(1), growth(2)};
    StrainTip tip;
    tip.found = true;
    tip.x = 3250;
    tip.y = 350;
    tip.threshold = 0.1;
    tip.band_size = 9;
    e.strain_tip = EntryStrainTip{tip, slip - 50};
    e.strain_map = "figures/strain_0001.png";
    e.top_pregrowth_breach_evidence = true;
    e.breached = true;
    return e;
}

RunMetrics run()
{
    RunMetrics m;
    m.run_dir = "/runs/x";
    m.scene = "synthetic";
    m.options.threshold_deg = 3;
    m.options.sensitivity_deg = {2, 5};
    m.options.bin_width_m = 11;
    m.options.smooth_bins = 5;
    m.options.min_elements = 2;
    m.options.strain_window_m = 50;
    m.entries = {entry(0), entry(250), entry(500)};
    m.entries[2].horizons.push_back(horizon(4, 2, 0.125));  // a third growth horizon, deposited by 500 m: fanning
    RunSummary& s = m.summary;
    s.geometry = RunGeometry{6250, 2770, 3125, 70, "left", 3125, "mirrored"};
    s.bin_width_m = 11;
    s.threshold_deg = 3;
    s.breach_slip_m = 250;
    s.breach_slip_snapshots_m = 250;
    s.breach_criterion = BreachRecord{110, 200, 2, 200, 225, 150, 175};
    s.bond_band_available = true;
    s.bond_band_breach_slip_m = 275;
    s.noise_floor = NoiseFloor{0, 4, 6, 120};
    s.top_pregrowth_bonded_blocks_at_start = 3;
    DipProfileAt at;
    at.slip_m = 250;
    at.pregrowth = {horizon(0, 0, 1.0)};
    at.max_limb_dip_p95_deg = 10;
    at.max_limb_dip_p95_layer = 0;
    at.max_limb_dip_max_deg = 12;
    at.widening = widening(0.3);
    at.top_pregrowth_offset = true;
    s.at_250m = at;
    s.tip_height_vs_slip = {{0, 0}, {250, 400}};
    s.strain_tip_height_vs_slip = {{250, 350}};
    s.bond_band_height_vs_slip = {{250, metrics_nan}};
    s.propagation_to_slip = 1.6;
    s.ps = PropagationToSlip{2.1, 3.2, 2.8, 2.9};
    s.max_syncline_width_after_breach_m = 500;
    s.max_anticline_width_after_breach_m = 450;
    s.final_entry = FinalEntry{{500, {growth(1)}}, 500, 450, widening(0.3), widening(0.2)};
    s.growth_at_snapshots = {{250, {growth(1), growth(2)}}};
    return m;
}

TEST(MetricsFile, WrittenAndReadBackIsTheSameRun)
{
    const RunMetrics m = run();
    const json written = metrics_json(m);
    const RunMetrics back = metrics_from_json(written);
    EXPECT_EQ(metrics_json(back).dump(1), written.dump(1));  // every field the writer writes, the reader reads
    // typed values back
    ASSERT_EQ(back.entries.size(), 3u);
    const HorizonRecord& h = back.entries[1].horizons[1];
    EXPECT_EQ(h.layer, 1);
    EXPECT_EQ(h.merged_layers, std::vector<int>{11});
    EXPECT_EQ(h.bonds.blocks, 2);
    ASSERT_TRUE(h.tanh_fit && h.profile && h.zone_m);
    EXPECT_EQ(h.tanh_fit->width_m, 500.0);
    EXPECT_TRUE(std::isnan(h.profile->z_m[2]));
    EXPECT_EQ(h.widths_m.size(), 3u);
    EXPECT_EQ(back.entries[2].strain_tip->from_slip_m, 450.0);
    EXPECT_EQ(back.summary.geometry.hanging_wall, "left");
    EXPECT_EQ(back.summary.final_entry->growth.size(), 1u);
    EXPECT_EQ(back.summary.top_pregrowth_bonded_blocks_at_start, std::optional<int>(3));
    EXPECT_TRUE(std::isnan(back.summary.bond_band_height_vs_slip[0][1]));
    EXPECT_EQ(back.options.sensitivity_deg, (std::vector<double>{2, 5}));

    // the same through the file
    stratadem::testing::TempDir dir;
    write_metrics_file(dir / metrics_file_name, m);
    EXPECT_EQ(metrics_json(read_metrics_file(dir / metrics_file_name)), written);
}

TEST(MetricsFile, NullsAndLeftOutFields)
{
    RunMetrics m = run();
    MetricsEntry& e = m.entries[0];
    e.horizons[0].merged_layers.clear();
    e.horizons[0].profile.reset();
    e.horizons[0].tanh_fit.reset();
    e.horizons[0].zone_m.reset();
    e.horizons[0].throw_m = metrics_nan;
    e.strain_tip.reset();
    e.strain_map.clear();
    m.summary.at_750m.reset();
    m.summary.noise_floor.reset();
    const json j = metrics_json(m);
    EXPECT_EQ(j["format"], "stratadem-metrics-1");
    const json& h = j["entries"][0]["horizons"][0];
    for (const char* key : {"merged_layers", "profile"}) EXPECT_FALSE(h.contains(key)) << key;
    for (const char* key : {"tanh_fit", "zone_m", "throw_m"}) EXPECT_TRUE(h.at(key).is_null()) << key;
    for (const char* key : {"strain_tip", "strain_map"}) EXPECT_FALSE(j["entries"][0].contains(key)) << key;
    EXPECT_TRUE(j["summary"].at("at_750m").is_null());
    EXPECT_FALSE(j["summary"].contains("noise_floor"));
    EXPECT_EQ(h["widths_m"], json({{"2", 400.0}, {"3", 300.0}, {"5", 150.0}}));
    const RunMetrics back = metrics_from_json(j);
    EXPECT_TRUE(std::isnan(back.entries[0].horizons[0].throw_m));
    EXPECT_FALSE(back.entries[0].horizons[0].tanh_fit || back.entries[0].strain_tip || back.summary.noise_floor);
    // a number the file lacks reads as NaN
    json partial = j;
    partial["entries"][0].erase("max_syncline_width_m");
    EXPECT_TRUE(std::isnan(metrics_from_json(partial).entries[0].max_syncline_width_m));
    EXPECT_THROW(metrics_from_json(json::object()), std::invalid_argument);
    EXPECT_THROW(metrics_from_json(json::array()), std::invalid_argument);
}

TEST(MetricsFile, EveryEnsembleQuantitySurvivesTheFile)
{
    const RunMetrics m = run();
    const RunMetrics back = metrics_from_json(metrics_json(m));
    for (const EnsembleMetricInfo& k : ensemble_entry_metrics()) {
        const double v = entry_metric(back.entries[1], k.key);
        EXPECT_TRUE(std::isfinite(v)) << k.key << ": the writer does not write what the ensemble reads";
        EXPECT_EQ(v, entry_metric(m.entries[1], k.key)) << k.key;
    }
    for (const EnsembleMetricInfo& k : ensemble_summary_metrics()) {
        const double v = summary_metric(back, k.key);
        EXPECT_TRUE(std::isfinite(v)) << k.key << ": the writer does not write what the ensemble reads";
        EXPECT_EQ(v, summary_metric(m, k.key)) << k.key;
    }
    EXPECT_EQ(entry_metric(back.entries[1], "top_pregrowth_throw_m"), 110.0);  // of the top pregrowth horizon
    EXPECT_EQ(entry_metric(back.entries[1], "growth2_hw_fault_dip_deg"), -1.0);
}

TEST(MetricsFile, RunSummaryOverTypedEntries)
{
    std::vector<MetricsEntry> entries;
    for (const double slip : {0.0, 240.0, 250.0, 275.0}) {
        MetricsEntry e = entry(slip);
        e.snapshot = slip == 240.0;                     // the snapshot within 30 m is preferred to the nearer frame
        e.tip_height_m = slip == 250.0 ? 100.0 : slip;  // the envelope keeps the maximum so far
        e.bond_band.at_top = false;
        for (HorizonRecord& h : e.horizons) h.ends_apart = h.offset = slip > 200;
        entries.push_back(e);
    }
    BreachCriterion bc;
    bc.persist = 1;
    bc.min_offset_m = 50;
    const RunSummary s = summarise_run(entries, RunGeometry{}, 11, 3, bc);
    EXPECT_EQ(entries[2].tip_height_envelope_m, 240.0);
    EXPECT_EQ(s.breach_slip_m, 240.0);
    EXPECT_FALSE(entries[0].breached);
    EXPECT_TRUE(entries[1].breached && entries[3].breached);
    ASSERT_TRUE(s.at_250m);
    EXPECT_EQ(s.at_250m->slip_m, 240.0);
    EXPECT_EQ(s.at_250m->pregrowth.size(), 2u);
    EXPECT_EQ(s.at_250m->max_limb_dip_p95_layer, 1);
    ASSERT_TRUE(s.at_750m);
    EXPECT_EQ(s.at_750m->slip_m, 275.0);  // no snapshot within 30 m: the nearest entry of all
    EXPECT_TRUE(std::isnan(s.bond_band_breach_slip_m));
    EXPECT_EQ(s.top_pregrowth_bonded_blocks_at_start, std::optional<int>(2));
    ASSERT_TRUE(s.final_entry);
    EXPECT_EQ(s.final_entry->slip_m, 275.0);
    EXPECT_EQ(s.growth_at_snapshots.size(), 1u);
}

}  // namespace
