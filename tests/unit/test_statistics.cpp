// Ensemble statistics (repro/statistics.*): sample statistics and the Student-t confidence interval
// against hand-computed values (reference t quantiles from mpmath at 30 digits), the t distribution
// itself, and the aggregation of members' metrics.json (repro/ensemble.*) on synthetic metrics.
#include "repro/ensemble.hpp"
#include "repro/run_summary.hpp"
#include "repro/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace stratadem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_bits(double a, double b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(Statistics, TQuantilesMatchReferenceValues)
{
    // t_{0.975, ν} (mpmath, 30 digits)
    const std::vector<std::pair<double, double>> ref{{1, 12.7062047361747046460},   {2, 4.30265272974946385232},
                                                     {4, 2.77644510519779435780},   {9, 2.26215716279820554261},
                                                     {29, 2.04522964213270429819},  {100, 1.98397151852355228660},
                                                     {1000, 1.96233908082640848500}};
    for (const auto& [dof, t] : ref) {
        EXPECT_NEAR(student_t_quantile(0.975, dof), t, 1e-12 * t) << "dof " << dof;
        EXPECT_NEAR(student_t_quantile(0.025, dof), -t, 1e-12 * t) << "dof " << dof;  // symmetric
    }
    EXPECT_NEAR(student_t_quantile(0.995, 3), 5.84090930973335726068, 1e-11);
    EXPECT_EQ(student_t_quantile(0.5, 7), 0.0);
    // large ν tends to the normal quantile 1.959963984540054
    EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.959963984540054, 1e-6);
    EXPECT_THROW(student_t_quantile(0.0, 3), std::invalid_argument);
    EXPECT_THROW(student_t_quantile(1.0, 3), std::invalid_argument);
    EXPECT_THROW(student_t_quantile(0.9, 0), std::invalid_argument);
}

TEST(Statistics, TDistributionAndIncompleteBeta)
{
    EXPECT_NEAR(student_t_cdf(1.5, 7), 0.911350756505014983, 1e-14);
    EXPECT_NEAR(student_t_cdf(-1.5, 7), 1.0 - 0.911350756505014983, 1e-14);
    EXPECT_DOUBLE_EQ(student_t_cdf(0.0, 3), 0.5);
    for (const double dof : {1.0, 3.0, 10.0, 57.0})
        for (const double p : {0.6, 0.9, 0.975, 0.999})
            EXPECT_NEAR(student_t_cdf(student_t_quantile(p, dof), dof), p, 1e-13);
    EXPECT_NEAR(regularized_incomplete_beta(0.3, 2.5, 0.5), 0.0189271240719456516535, 1e-15);
    EXPECT_NEAR(regularized_incomplete_beta(0.8, 10, 3), 0.55834574848, 1e-14);  // polynomial: exact
    EXPECT_NEAR(regularized_incomplete_beta(0.25, 3, 4), 0.16943359375, 1e-15);  // exact: 347/2048
    EXPECT_EQ(regularized_incomplete_beta(0.0, 2, 3), 0.0);
    EXPECT_EQ(regularized_incomplete_beta(1.0, 2, 3), 1.0);
}

TEST(Statistics, TwoValues)
{
    // {1, 3}: mean 2, sd = √2, half-width = t(0.975, 1) · √2 / √2 = 12.7062...
    const SampleStatistics s = describe_sample({1.0, 3.0});
    EXPECT_EQ(s.n, 2u);
    EXPECT_EQ(s.missing, 0u);
    EXPECT_DOUBLE_EQ(s.mean, 2.0);
    EXPECT_DOUBLE_EQ(s.sd, std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 3.0);
    EXPECT_DOUBLE_EQ(s.median, 2.0);
    EXPECT_NEAR(s.ci_half_width, 12.7062047361747046, 1e-12);
    EXPECT_NEAR(s.ci_low, -10.7062047361747046, 1e-12);
    EXPECT_NEAR(s.ci_high, 14.7062047361747046, 1e-12);
}

TEST(Statistics, FiveValues)
{
    // {2, 4, 4, 5, 9}: mean 4.8; squared deviations 7.84 + 0.64 + 0.64 + 0.04 + 17.64 = 26.8; var 26.8 / 4 =
    // 6.7; sd √6.7 = 2.5884358211; half-width 2.7764451052 · 2.5884358211 / √5 = 3.2139675707
    const SampleStatistics s = describe_sample({2, 4, 4, 5, 9});
    EXPECT_EQ(s.n, 5u);
    EXPECT_DOUBLE_EQ(s.mean, 4.8);
    EXPECT_NEAR(s.sd, std::sqrt(6.7), 1e-15);
    EXPECT_DOUBLE_EQ(s.median, 4.0);
    EXPECT_DOUBLE_EQ(s.min, 2.0);
    EXPECT_DOUBLE_EQ(s.max, 9.0);
    EXPECT_NEAR(s.ci_half_width, 3.21396757073199175841, 1e-12);
    EXPECT_NEAR(s.ci_low, 1.58603242926800824159, 1e-12);
    EXPECT_NEAR(s.ci_high, 8.01396757073199175841, 1e-12);
}

TEST(Statistics, TenValuesWithMissingOnes)
{
    // 1..9 and 10.5 (NaN and ∞ skipped): mean 55.5 / 10 = 5.55; Σ(x − 5.55)² = 87.225, var 9.6917, sd 3.1131;
    // half-width t(0.975, 9) · sd / √10 = 2.2621571628 · 3.1131441770 / 3.1622776602 = 2.2270091863
    const SampleStatistics s =
        describe_sample({1, 2, kNaN, 3, 4, 5, 6, std::numeric_limits<double>::infinity(), 7, 8, 9, 10.5});
    EXPECT_EQ(s.n, 10u);
    EXPECT_EQ(s.missing, 2u);
    EXPECT_NEAR(s.mean, 5.55, 1e-15);
    EXPECT_NEAR(s.sd, std::sqrt(87.225 / 9.0), 1e-14);
    EXPECT_DOUBLE_EQ(s.median, 5.5);
    EXPECT_NEAR(s.ci_half_width, 2.22700918628525587744, 1e-12);
    EXPECT_NEAR(s.ci_low, 3.32299081371474412256, 1e-12);
    EXPECT_NEAR(s.ci_high, 7.77700918628525587744, 1e-12);
}

TEST(Statistics, SmallAndEmptySamples)
{
    const SampleStatistics none = describe_sample({kNaN, kNaN});
    EXPECT_EQ(none.n, 0u);
    EXPECT_EQ(none.missing, 2u);
    EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.sd) && std::isnan(none.min) && std::isnan(none.ci_low));
    const SampleStatistics one = describe_sample({4.25});
    EXPECT_EQ(one.n, 1u);
    EXPECT_EQ(one.mean, 4.25);
    EXPECT_EQ(one.min, 4.25);
    EXPECT_EQ(one.max, 4.25);
    EXPECT_EQ(one.median, 4.25);
    EXPECT_TRUE(std::isnan(one.sd));
    EXPECT_TRUE(std::isnan(one.ci_half_width));
    const SampleStatistics same = describe_sample({3, 3, 3});
    EXPECT_EQ(same.sd, 0.0);
    EXPECT_EQ(same.ci_low, 3.0);
    EXPECT_EQ(same.ci_high, 3.0);
    EXPECT_THROW(describe_sample({1, 2}, 1.0), std::invalid_argument);
    // a 90% interval is narrower: t(0.95, 4) = 2.1318467863
    const SampleStatistics s90 = describe_sample({2, 4, 4, 5, 9}, 0.90);
    EXPECT_NEAR(s90.ci_half_width, 2.13184678632665 * std::sqrt(6.7) / std::sqrt(5.0), 1e-10);
}

TEST(Statistics, DeterministicBits)
{
    std::vector<double> v;
    for (int i = 0; i < 37; ++i) v.push_back(std::sin(0.37 * i) * 1e3 + 1.0 / (i + 1));
    const SampleStatistics a = describe_sample(v), b = describe_sample(v);
    EXPECT_TRUE(same_bits(a.mean, b.mean) && same_bits(a.sd, b.sd) && same_bits(a.ci_low, b.ci_low) &&
                same_bits(a.ci_high, b.ci_high) && same_bits(a.median, b.median));
    // the mean is the left-to-right sum divided by n
    double sum = 0;
    for (const double x : v) sum += x;
    EXPECT_TRUE(same_bits(a.mean, sum / 37.0));
}

// ---- aggregation -------------------------------------------------------------------------------------

json horizon(int layer, int package, double p95, double width, double z_ref, bool offset = false)
{
    return {{"layer", layer},
            {"package", package},
            {"limb_dip_p95_deg", p95},
            {"limb_dip_max_deg", p95 + 5},
            {"width_m", width},
            {"z_ref_m", z_ref},
            {"offset", offset},
            {"throw_m", offset ? json(50.0) : json()},
            {"tanh_fit", {{"significant", true}, {"width_m", width * 0.5}, {"limb_dip_deg", p95 * 2}}}};
}

json entry(double slip, double scale, bool breached)
{
    json e;
    e["slip_m"] = slip;
    e["top_pregrowth_layer"] = 1;
    e["top_pregrowth_offset"] = breached;
    e["tip_height_m"] = 100.0 * scale;
    e["tip_height_envelope_m"] = 120.0 * scale;
    e["max_syncline_width_m"] = breached ? json(300.0 * scale) : json();
    e["max_anticline_width_m"] = json();
    e["widening"] = {{"slope", 0.5 * scale}};
    e["widening_fit"] = {{"slope", nullptr}};
    e["horizons"] =
        json::array({horizon(0, 0, 10 * scale, 400 * scale, 200), horizon(1, 0, 20 * scale, 300 * scale, 450, breached),
                     horizon(2, 1, 99, 9999, 900)});  // a growth horizon: never counted
    e["growth"] = json::array(
        {{{"package", 1}, {"t_min_ratio", 0.5 * scale}, {"t_max_ratio", 1.0}, {"expansion_index", nullptr}}});
    return e;
}

RunMetrics metrics(double scale, double breach_slip)
{
    json m;
    m["format"] = "stratadem-metrics-1";
    m["entries"] = json::array({entry(0, scale, false), entry(25.0001, scale, false), entry(250.0002, scale, false),
                                entry(500.01, scale, true)});
    m["summary"] = {{"breach_slip_m", std::isfinite(breach_slip) ? json(breach_slip) : json()},
                    {"propagation_to_slip", 2.0 * scale},
                    {"noise_floor", {{"median_limb_dip_p95_deg", 6.0}, {"median_width_m", 250.0}}}};
    return metrics_from_json(m);
}

TEST(EnsembleAggregation, EntryMetricsAndNearestEntry)
{
    const RunMetrics m = metrics(1.0, 500);
    EXPECT_EQ(entry_near_slip(m, 250, 30), 2);
    EXPECT_EQ(entry_near_slip(m, 20, 30), 1);    // 25 is nearer than 0
    EXPECT_EQ(entry_near_slip(m, 750, 30), -1);  // nothing within 30 m
    EXPECT_EQ(entry_near_slip(m, 530, 30), 3);
    const MetricsEntry& e = m.entries[3];
    EXPECT_EQ(entry_metric(e, "max_limb_dip_p95_deg"), 20.0);  // max over pregrowth (the growth 99 left out)
    EXPECT_EQ(entry_metric(e, "top_limb_dip_p95_deg"), 20.0);
    EXPECT_EQ(entry_metric(e, "max_limb_dip_p95_height_m"), 450.0);  // layer 1's z_ref
    EXPECT_EQ(entry_metric(e, "max_monocline_width_m"), 400.0);
    EXPECT_EQ(entry_metric(e, "max_tanh_width_m"), 200.0);
    EXPECT_EQ(entry_metric(e, "top_pregrowth_offset"), 1.0);
    EXPECT_EQ(entry_metric(e, "top_pregrowth_z_m"), 450.0);
    EXPECT_EQ(entry_metric(e, "top_pregrowth_throw_m"), 50.0);
    EXPECT_EQ(entry_metric(e, "max_syncline_width_m"), 300.0);
    EXPECT_TRUE(std::isnan(entry_metric(e, "max_anticline_width_m")));
    EXPECT_EQ(entry_metric(e, "growth1_t_min_ratio"), 0.5);
    EXPECT_TRUE(std::isnan(entry_metric(e, "growth1_expansion_index")));
    EXPECT_TRUE(std::isnan(entry_metric(e, "growth2_t_min_ratio")));
    EXPECT_TRUE(std::isnan(entry_metric(e, "widening_fit_slope")));
    EXPECT_EQ(summary_metric(m, "breach_slip_m"), 500.0);
    EXPECT_EQ(summary_metric(m, "breached"), 1.0);
    EXPECT_EQ(summary_metric(metrics(1.0, kNaN), "breached"), 0.0);
    EXPECT_EQ(summary_metric(m, "final_slip_m"), 500.01);
}

TEST(EnsembleAggregation, AggregatesMembersInSeedOrder)
{
    std::vector<EnsembleMember> members(3);
    const double scales[] = {1.0, 2.0, 0.0};
    for (int i = 0; i < 3; ++i) {
        members[i].seed = 7 + i;
        members[i].dir = "members/seed-" + std::to_string(7 + i);
        members[i].ok = i != 2;
        if (members[i].ok) members[i].metrics = metrics(scales[i], i == 0 ? 500.0 : kNaN);
    }
    members[2].failed_step = "run";
    members[2].exit_status = 3;
    members[2].log = "logs/seed-9.txt";
    EnsembleDescription d;
    d.scene = "scene.toml";
    d.scene_name = "test";
    d.first_seed = 7;
    d.seeds = 3;
    const json e = aggregate_ensemble(d, members);
    EXPECT_EQ(e["format"], "stratadem-ensemble-1");
    EXPECT_FALSE(e["complete"].get<bool>());
    EXPECT_EQ(e["members_done"], 2);
    EXPECT_EQ(e["members"][2]["status"], "failed");
    EXPECT_EQ(e["members"][2]["exit_status"], 3);
    ASSERT_EQ(e["at_slip"].size(), 6u);
    EXPECT_EQ(e["at_slip"][0]["slip_m"], 250.0);
    const json& dip250 = e["at_slip"][0]["metrics"]["max_limb_dip_p95_deg"];
    EXPECT_EQ(dip250["n"], 2);
    EXPECT_EQ(dip250["missing"], 1);
    EXPECT_EQ(dip250["values"], json::array({20.0, 40.0, nullptr}));
    EXPECT_DOUBLE_EQ(dip250["mean"].get<double>(), 30.0);
    EXPECT_NEAR(dip250["sd"].get<double>(), std::sqrt(200.0), 1e-12);
    EXPECT_NEAR(dip250["ci95_half_width"].get<double>(), 12.7062047361747046 * std::sqrt(200.0) / std::sqrt(2.0), 1e-9);
    // the 500 m entry: breached in both; nothing at 750 m and beyond
    EXPECT_EQ(e["at_slip"][1]["metrics"]["top_pregrowth_offset"]["mean"], 1.0);
    EXPECT_EQ(e["at_slip"][2]["metrics"]["max_limb_dip_p95_deg"]["n"], 0);
    EXPECT_TRUE(e["at_slip"][2]["metrics"]["max_limb_dip_p95_deg"]["mean"].is_null());
    // final = last entry (500 m)
    EXPECT_EQ(e["final"]["metrics"]["max_syncline_width_m"]["values"], json::array({300.0, 600.0, nullptr}));
    // summary: breach slip of the one breached member; fraction breached 1/2
    EXPECT_EQ(e["summary"]["breach_slip_m"]["n"], 1);
    EXPECT_EQ(e["summary"]["breach_slip_m"]["mean"], 500.0);
    EXPECT_TRUE(e["summary"]["breach_slip_m"]["sd"].is_null());
    EXPECT_EQ(e["summary"]["breached"]["mean"], 0.5);
    EXPECT_EQ(e["summary"]["propagation_to_slip"]["values"], json::array({2.0, 4.0, nullptr}));
    // the same input gives the same text
    EXPECT_EQ(aggregate_ensemble(d, members).dump(), e.dump());

    const std::string md = ensemble_markdown(e);
    EXPECT_NE(md.find("# Ensemble: test"), std::string::npos);
    EXPECT_NE(md.find("| max_limb_dip_p95_deg | deg | 2 | 30 |"), std::string::npos) << md;
    EXPECT_NE(md.find("seed 9: run exited with status 3"), std::string::npos) << md;
    EXPECT_NE(md.find("**incomplete**"), std::string::npos);
}

//! A fit of trishear.json as the ensemble reads it.
TrishearFitSummary trishear_fit(double slip, double ps, double apical, double dip, double misfit)
{
    TrishearFitSummary f;
    f.target_slip_m = std::round(slip);
    f.slip_m = slip;
    f.ps = ps;
    f.apical_deg = apical;
    f.dip_deg = dip;
    f.misfit_m = misfit;
    return f;
}

TEST(EnsembleAggregation, TrishearRowsAtEachTargetSlip)
{
    // seeds 7, 8: fits at 250 and 500 m (the entries' slips); seed 9: no trishear.json; seed 10 failed (its
    // fits never count)
    std::vector<EnsembleMember> members(4);
    for (int i = 0; i < 4; ++i) {
        members[i].seed = 7 + i;
        members[i].dir = "members/seed-" + std::to_string(7 + i);
        members[i].ok = i != 3;
        if (members[i].ok) members[i].metrics = metrics(1.0 + i, kNaN);
    }
    members[0].trishear = {trishear_fit(250.0002, 2.0, 60, 70, 1.5), trishear_fit(500.01, 3.0, 50, 68, 2.5)};
    members[1].trishear = {trishear_fit(250.0002, 4.0, 40, 72, 3.5), trishear_fit(500.01, 5.0, 45, 66, 4.5)};
    members[3].trishear = {trishear_fit(250.0002, 99, 99, 99, 99)};
    members[3].failed_step = "run";
    EnsembleDescription d;
    d.scene = "scene.toml";
    d.scene_name = "test";
    d.first_seed = 7;
    d.seeds = 4;
    const json e = aggregate_ensemble(d, members);
    for (const EnsembleMetricInfo& k : ensemble_trishear_metrics()) EXPECT_TRUE(e["definitions"].contains(k.key));
    EXPECT_EQ(e["definitions"]["trishear_ps"]["unit"], "1");
    EXPECT_EQ(e["definitions"]["trishear_apical_deg"]["unit"], "deg");
    const json& at250 = e["at_slip"][0]["metrics"];
    const struct {
        const char* key;
        double a, b;
    } rows250[] = {{"trishear_ps", 2, 4},
                   {"trishear_apical_deg", 60, 40},
                   {"trishear_dip_deg", 70, 72},
                   {"trishear_misfit_m", 1.5, 3.5}};
    for (const auto& r : rows250) {
        const json& st = at250[r.key];
        EXPECT_EQ(st["n"], 2) << r.key;
        EXPECT_EQ(st["missing"], 2) << r.key;
        EXPECT_EQ(st["values"], json::array({r.a, r.b, nullptr, nullptr})) << r.key;
        EXPECT_DOUBLE_EQ(st["mean"].get<double>(), (r.a + r.b) / 2) << r.key;
        EXPECT_NEAR(st["sd"].get<double>(), std::abs(r.a - r.b) / std::sqrt(2.0), 1e-12) << r.key;
        // the same statistics as the entry metrics: describe_sample over the members' values
        const SampleStatistics s = describe_sample({r.a, r.b, kNaN, kNaN});
        EXPECT_EQ(st["ci95_half_width"].get<double>(), s.ci_half_width) << r.key;
    }
    const json& at500 = e["at_slip"][1]["metrics"];
    EXPECT_DOUBLE_EQ(at500["trishear_ps"]["mean"].get<double>(), 4.0);
    EXPECT_NEAR(at500["trishear_ps"]["sd"].get<double>(), std::sqrt(2.0), 1e-12);
    EXPECT_DOUBLE_EQ(at500["trishear_misfit_m"]["mean"].get<double>(), 3.5);
    EXPECT_EQ(e["at_slip"][2]["metrics"]["trishear_ps"]["n"], 0);  // 750 m: no fit within 30 m
    // per target slip only
    EXPECT_FALSE(e["final"]["metrics"].contains("trishear_ps"));
    EXPECT_EQ(trishear_fit_near_slip(members[0].trishear, 520, 30), 1);
    EXPECT_EQ(trishear_fit_near_slip(members[0].trishear, 540, 30), -1);
    EXPECT_EQ(trishear_metric(members[1].trishear[0], "trishear_dip_deg"), 72.0);
    EXPECT_TRUE(std::isnan(trishear_metric(members[1].trishear[0], "no_such_key")));
    const std::string md = ensemble_markdown(e);
    EXPECT_NE(md.find("| trishear_ps | 1 | 2 | 3 | 1.414 |"), std::string::npos) << md;
    EXPECT_NE(md.find("| trishear_apical_deg | deg | 2 | 50 |"), std::string::npos) << md;
    EXPECT_NE(md.find("* `trishear_misfit_m` (m): "), std::string::npos) << md;

    // without trishear.json in any member that is ok: no trishear key anywhere, the bytes of before
    for (auto& m : members)
        if (m.ok) m.trishear.clear();
    const json plain = aggregate_ensemble(d, members);
    EXPECT_EQ(plain.dump().find("trishear"), std::string::npos);
    EXPECT_EQ(ensemble_markdown(plain).find("trishear"), std::string::npos);
}

InterfaceSlipSummary interface_slip_at(double slip, double up, double down)
{
    InterfaceSlipSummary s;
    s.slip_m = slip;
    s.interfaces = 10;
    s.up_dip_m = up;
    s.down_dip_m = down;
    s.zone_width_m = 100 * up;
    s.zone_widening = 0.1 * down;
    s.footwall_slide_m = up + down;
    return s;
}

TEST(EnsembleAggregation, InterfaceSlipRowsFromTheSnapshotNearestEachTargetSlip)
{
    // seed 1: snapshots at 0, 250, 500 m; seed 2: at 0, 250 m; seed 3 failed (never counts)
    std::vector<EnsembleMember> members(3);
    for (int i = 0; i < 3; ++i) {
        members[i].seed = 1 + i;
        members[i].dir = "members/seed-" + std::to_string(1 + i);
        members[i].ok = i != 2;
        if (members[i].ok) members[i].metrics = metrics(1.0 + i, kNaN);
    }
    members[0].interface_slip = {interface_slip_at(0, 0, 0), interface_slip_at(250.001, 4, 1),
                                 interface_slip_at(500.002, 8, 2)};
    members[1].interface_slip = {interface_slip_at(0, 0, 0), interface_slip_at(249.99, 6, 3)};
    members[2].interface_slip = {interface_slip_at(250, 99, 99)};
    members[2].failed_step = "run";
    EnsembleDescription d;
    d.scene = "scene.toml";
    d.scene_name = "test";
    d.seeds = 3;
    const json e = aggregate_ensemble(d, members);
    for (const EnsembleMetricInfo& k : ensemble_interface_slip_metrics()) EXPECT_TRUE(e["definitions"].contains(k.key));
    EXPECT_EQ(e["definitions"]["interface_slip_zone_widening"]["unit"], "m/m");
    const json& at250 = e["at_slip"][0]["metrics"];
    EXPECT_EQ(at250["interface_up_dip_slip_m"]["values"], json::array({4.0, 6.0, nullptr}));
    EXPECT_EQ(at250["interface_down_dip_slip_m"]["values"], json::array({1.0, 3.0, nullptr}));
    EXPECT_EQ(at250["interface_slip_zone_width_m"]["values"], json::array({400.0, 600.0, nullptr}));
    EXPECT_EQ(at250["interface_footwall_slide_m"]["values"], json::array({5.0, 9.0, nullptr}));
    EXPECT_EQ(e["at_slip"][1]["metrics"]["interface_up_dip_slip_m"]["values"], json::array({8.0, nullptr, nullptr}));
    EXPECT_FALSE(e.dump().find("trishear") != std::string::npos);  // no member has a trishear fit
    EXPECT_NE(ensemble_markdown(e).find("| interface_up_dip_slip_m | m | 2 | 5 |"), std::string::npos)
        << ensemble_markdown(e);
    for (auto& m : members) m.interface_slip.clear();
    EXPECT_EQ(aggregate_ensemble(d, members).dump().find("interface_"), std::string::npos);
}

TEST(EnsembleAggregation, CoverFaultRowsFromTheSnapshotNearestEachTargetSlip)
{
    std::vector<EnsembleMember> members(2);
    for (int i = 0; i < 2; ++i) {
        members[i].seed = 1 + i;
        members[i].dir = "members/seed-" + std::to_string(1 + i);
        members[i].ok = true;
        members[i].metrics = metrics(1.0 + i, kNaN);
    }
    CoverFaultsSummary a, b;
    a.slip_m = 250.0005, a.faults = 3, a.synthetic = 2, a.antithetic = 1, a.main_dip_deg = 72;
    b.slip_m = 249.99, b.faults = 1, b.synthetic = 1, b.main_dip_deg = 80;
    members[0].cover_faults = {a};
    members[1].cover_faults = {b};
    EnsembleDescription d;
    d.scene = "scene.toml";
    d.scene_name = "test";
    d.seeds = 2;
    const json e = aggregate_ensemble(d, members);
    for (const EnsembleMetricInfo& k : ensemble_cover_fault_metrics()) EXPECT_TRUE(e["definitions"].contains(k.key));
    const json& at250 = e["at_slip"][0]["metrics"];
    EXPECT_EQ(at250["cover_faults_synthetic_n"]["values"], json::array({2.0, 1.0}));
    EXPECT_EQ(at250["cover_faults_antithetic_n"]["values"], json::array({1.0, 0.0}));
    EXPECT_EQ(at250["cover_fault_main_dip_deg"]["values"], json::array({72.0, 80.0}));
    EXPECT_EQ(e["at_slip"][1]["metrics"]["cover_faults_n"]["n"], 0);  // no snapshot near 500 m
    EXPECT_NE(ensemble_markdown(e).find("| cover_fault_main_dip_deg | deg | 2 | 76 |"), std::string::npos)
        << ensemble_markdown(e);
    for (auto& m : members) m.cover_faults.clear();
    EXPECT_EQ(aggregate_ensemble(d, members).dump().find("cover_fault"), std::string::npos);
}

HorizonRecord growth_horizon(int layer, double dip)
{
    HorizonRecord h;
    h.layer = layer;
    h.package = 1;
    h.hw_fault_dip_deg = dip;
    return h;
}

TEST(GrowthFanning, SlopeOfTheBedDipAtTheFaultAgainstTheDepositionSlip)
{
    // layers 10, 11, 12 first appear at 100, 300 and 600 m of slip; at the last entry their dips at the fault
    // are 20, 14 and 2 deg (layer 13 has none): slope = sum dx dy / sum dx^2 over x = 0.1, 0.3, 0.6 km
    RunMetrics m;
    const double slips[] = {0, 100, 300, 600};
    for (int k = 0; k < 4; ++k) {
        MetricsEntry e;
        e.slip_m = slips[k];
        HorizonRecord pre;
        pre.layer = 0;
        pre.hw_fault_dip_deg = 40;  // pregrowth: never counted
        e.horizons.push_back(pre);
        for (int l = 10; l < 10 + k; ++l) e.horizons.push_back(growth_horizon(l, kNaN));
        m.entries.push_back(e);
    }
    m.entries.back().horizons = {m.entries.back().horizons[0], growth_horizon(10, 20), growth_horizon(11, 14),
                                 growth_horizon(12, 2), growth_horizon(13, kNaN)};
    const GrowthFanning f = growth_fanning(m);
    EXPECT_EQ(f.horizons, 3);
    const double xm = (0.1 + 0.3 + 0.6) / 3, ym = 12;
    double sxy = 0, sxx = 0;
    for (const auto& [x, y] : {std::pair{0.1, 20.0}, {0.3, 14.0}, {0.6, 2.0}})
        sxy += (x - xm) * (y - ym), sxx += (x - xm) * (x - xm);
    EXPECT_NEAR(f.slope_deg_per_km, sxy / sxx, 1e-9);
    EXPECT_LT(f.r, -0.99);
    m.entries.back().horizons.pop_back();
    m.entries.back().horizons.pop_back();  // two growth horizons left
    EXPECT_TRUE(std::isnan(growth_fanning(m).slope_deg_per_km));
    EXPECT_TRUE(std::isnan(growth_fanning(RunMetrics{}).slope_deg_per_km));
}

TEST(GrowthAngles, TopPregrowthDipAtTheFaultMinusTheOldestAndTheYoungestGrowthHorizons)
{
    // the top pregrowth horizon (layer 5) dips 40 deg at the fault; growth layers 10, 11, 12 appear at 100, 300,
    // 600 m and dip 35, 14, 2 deg at the last entry; layer 13 (the youngest) has no dip there
    RunMetrics m;
    for (const double slip : {0.0, 100.0, 300.0, 600.0}) {
        MetricsEntry e;
        e.slip_m = slip;
        e.top_pregrowth_layer = 5;
        m.entries.push_back(e);
    }
    m.entries[1].horizons = {growth_horizon(10, kNaN)};
    m.entries[2].horizons = {growth_horizon(11, kNaN), growth_horizon(10, kNaN)};
    HorizonRecord below, top;
    below.layer = 4, below.hw_fault_dip_deg = 60;  // a lower pregrowth horizon: not the top one
    top.layer = 5, top.hw_fault_dip_deg = 40;
    m.entries[3].horizons = {
        below, top, growth_horizon(12, 2), growth_horizon(10, 35), growth_horizon(11, 14), growth_horizon(13, kNaN)};
    const GrowthAngles a = growth_angles(m);
    EXPECT_DOUBLE_EQ(a.to_oldest_deg, 40.0 - 35.0);
    EXPECT_DOUBLE_EQ(a.to_youngest_deg, 40.0 - 2.0);
    m.entries[3].horizons[1].hw_fault_dip_deg = kNaN;
    EXPECT_TRUE(std::isnan(growth_angles(m).to_youngest_deg));
    EXPECT_TRUE(std::isnan(growth_angles(RunMetrics{}).to_oldest_deg));
}

}  // namespace
