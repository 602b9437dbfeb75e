// `stratadem trishear RUN_DIR` run as the program on a synthetic run: a metrics.json (written with
// repro/metrics_file.hpp) whose snapshot entry at 250 m of slip carries pregrowth horizon profiles folded by a
// known trishear model (normal fault, dip 70°, P/S 2, apical angle 60°, 8 horizons over a 6.25 km section);
// the fit read back with read_trishear_file recovers P/S and the apical angle, a target beyond the run is
// skipped and two targets of one snapshot are fitted once; bad input exits 2 with its message. And
// `stratadem ensemble` over two such finished members: the one that reached 250 m gets its trishear.json and
// the trishear rows of ensemble.json, the other gives missing values; a rerun fits nothing again, and
// --no-trishear fits nothing at all.
#include "repro/metrics_file.hpp"
#include "repro/trishear.hpp"
#include "repro/trishear_fit.hpp"
#include "tests/support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::contains;
using testing::TempDir;

constexpr double kWidth = 6250, kHeight = 2770, kTipX = 3125, kDip = 70, kSlip = 250;
constexpr double kBin = 25;  // m: bin width of the profiles

//! The truth: the basement tip at (3125, 0), P/S 2 and apical angle 60° over 250 m of normal slip.
TrishearParams truth()
{
    TrishearParams p;
    p.tip_x = kTipX;
    p.tip_y = 0;
    p.dip_deg = kDip;
    p.apical_deg = 60;
    p.ps = 2;
    p.slip = kSlip;
    p.normal = true;
    return p;
}

//! A binned profile of the horizon at height z, flat or folded by `p` (z of each bin centre interpolated
//! linearly between the deformed points; bins the points do not cover are NaN).
HorizonProfile profile(double z, const TrishearParams* p)
{
    TrishearPoints pts;
    for (double x = -400; x <= kWidth + 400; x += 5) pts.emplace_back(x, z);
    if (p) trishear_forward(*p, pts, 1.0, 1e-9);
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
    HorizonProfile h;
    h.x0_m = kBin / 2;
    h.dx_m = kBin;
    const int bins = static_cast<int>(kWidth / kBin);
    h.split = bins / 2;
    for (int i = 0; i < bins; ++i) {
        const double x = h.x0_m + i * kBin;
        const auto hi = std::lower_bound(pts.begin(), pts.end(), x, [](const auto& q, double v) { return q.x() < v; });
        double v = metrics_nan;
        if (hi != pts.begin() && hi != pts.end()) {
            const auto lo = hi - 1;
            v = lo->y() + (hi->y() - lo->y()) * (x - lo->x()) / (hi->x() - lo->x());
        }
        h.z_m.push_back(v);
        h.z_raw_m.push_back(v);
        h.dip_deg.push_back(0.0);
        if (std::isfinite(v)) h.z_m.back() = h.z_raw_m.back() = std::round(v * 100) / 100;  // as metrics.json has it
    }
    return h;
}

MetricsEntry entry(double slip, bool snapshot)
{
    MetricsEntry e;
    e.slip_m = slip;
    e.snapshot = snapshot;
    e.file = snapshot ? "snapshots/snap.h5" : "frames/frame.h5";
    if (!snapshot) return e;
    const TrishearParams p = [&] {
        TrishearParams q = truth();
        q.slip = slip;
        return q;
    }();
    for (int k = 0; k < 8; ++k) {  // pregrowth tops at z = 600 ... 2700 m, all above the final tip (470 m)
        HorizonRecord h;
        h.layer = k;
        h.package = 0;
        h.z_ref_m = 600 + 300 * k;
        h.profile = profile(h.z_ref_m, slip > 0 ? &p : nullptr);
        e.horizons.push_back(h);
    }
    HorizonRecord growth;  // a growth horizon with a profile: never fitted (its points would spoil the fit)
    growth.layer = 8;
    growth.package = 1;
    growth.profile = profile(2740, nullptr);
    for (std::size_t i = 0; i < growth.profile->z_m.size(); ++i) growth.profile->z_m[i] += 40 * std::sin(0.1 * i);
    e.horizons.push_back(growth);
    e.top_pregrowth_layer = 7;
    return e;
}

//! A run directory holding only a metrics.json with entries at 0 (snapshot), half `last` (frame) and `last`
//! m (snapshot).
void write_synthetic_run(const std::string& dir, double last = kSlip)
{
    RunMetrics m;
    m.run_dir = dir;
    m.scene = "synthetic.toml";
    RunGeometry& g = m.summary.geometry;
    g.width_m = kWidth;
    g.height_m = kHeight;
    g.tip_x_m = kTipX;
    g.dip_deg = kDip;
    g.hanging_wall = "right";
    g.canonical_tip_x_m = kTipX;
    g.x_frame = "as in the run";
    m.summary.bin_width_m = kBin;
    m.entries = {entry(0, true), entry(last / 2, false), entry(last, true)};
    fs::create_directories(dir);
    write_metrics_file((fs::path(dir) / metrics_file_name).string(), m);
}

bool python_with_matplotlib()
{
    return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

TEST(TrishearCommand, RecoversTheSyntheticFoldSkipsBeyondTheRunAndFitsOneSnapshotOnce)
{
    TempDir tmp("stratadem-trishear");
    const std::string run = tmp / "run";
    write_synthetic_run(run);
    const auto t0 = std::chrono::steady_clock::now();
    // 255 m maps to the 250 m snapshot as 250 m does; 262.5 m is 12.5 m beyond the run: still the 250 m snapshot;
    // 263 and 900 m are beyond it
    const auto [status, text] = testing::run_stratadem_capture(
        {"trishear", run, "--at", "250,255,262.5,263,900", "--fix-dip"}, tmp / "out.txt");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ trishear ] stratadem trishear on the synthetic run: %.1f s\n%s", seconds, text.c_str());
    ASSERT_EQ(status, 0) << text;
    EXPECT_TRUE(
        contains(text, "target 255 m maps to the same snapshot entry (slip 250 m) as target 250 m: fitted once"))
        << text;
    EXPECT_TRUE(contains(text, "target 262.5 m maps to the same snapshot entry")) << text;
    EXPECT_TRUE(contains(text, "target 263 m is beyond the run: its last snapshot entry is at 250 m of slip")) << text;
    EXPECT_TRUE(contains(text, "target 900 m is beyond the run")) << text;

    const std::vector<TrishearFitSummary> fits = read_trishear_file(tmp / "run/trishear.json");
    ASSERT_EQ(fits.size(), 1u);
    const TrishearFitSummary& f = fits[0];
    EXPECT_EQ(f.target_slip_m, 250.0);
    EXPECT_EQ(f.slip_m, 250.0);
    EXPECT_NEAR(f.ps, 2.0, 0.2);  // within 10 %
    EXPECT_NEAR(f.apical_deg, 60.0, 3.0);
    EXPECT_EQ(f.dip_deg, 70.0);  // --fix-dip: the basement's
    EXPECT_NEAR(f.trishear_slip_m, 250.0, 0.2 * 250.0);
    EXPECT_LT(f.misfit_m, 1.0);
    EXPECT_LE(f.ps_spread.min, f.ps);
    EXPECT_GE(f.ps_spread.max, f.ps);
    EXPECT_LE(f.apical_spread.min, f.apical_deg);
    EXPECT_GE(f.apical_spread.max, f.apical_deg);
    EXPECT_EQ(f.dip_spread.min, 70.0);
    EXPECT_EQ(f.dip_spread.max, 70.0);
    // the document names its fitted layers: the 8 pregrowth tops, not the growth horizon
    const auto doc = nlohmann::json::parse(testing::read_text_file(tmp / "run/trishear.json"));
    EXPECT_EQ(doc["format"], "stratadem-trishear-1");
    EXPECT_EQ(doc["fits"][0]["layers"], nlohmann::json::array({0, 1, 2, 3, 4, 5, 6, 7}));
    if (python_with_matplotlib()) {
        EXPECT_TRUE(fs::is_regular_file(tmp / "run/figures/trishear_0250.png"))
            << testing::read_text_file(tmp / "run/trishear.log") << text;
    }
}

TEST(TrishearCommand, BadInputExitsTwoWithItsMessage)
{
    TempDir tmp("stratadem-trishear-bad");
    const std::string run = tmp / "run", empty = tmp / "empty";
    write_synthetic_run(run);
    fs::create_directories(empty);
    const struct {
        std::vector<std::string> args;
        std::vector<std::string> says;
    } cases[] = {
        {{"trishear", tmp / "missing"}, {"run directory", "missing' does not exist"}},
        {{"trishear", empty}, {"metrics.json does not exist", "run `stratadem analyse " + empty + "` first"}},
        {{"trishear", run, "--at", "0"}, {"--at: every slip must be a number of m > 0"}},
        {{"trishear", run, "--at", "250,-5"}, {"--at: every slip must be a number of m > 0"}},
        {{"trishear", run, "--at", "263"},
         {"target 263 m is beyond the run", "no target slip to fit (asked: 263 m)",
          "the run's last snapshot entry is at 250 m of slip", "at most 12.5 m beyond it"}},
        {{"trishear", run, "--at", "500,750"}, {"no target slip to fit (asked: 500 m, 750 m)", "at 250 m of slip"}},
        {{"trishear", run, "--step", "0"}, {"--step must be in (0, 100] m of slip"}},
    };
    for (const auto& c : cases) {
        const auto [status, text] = testing::run_stratadem_capture(c.args, tmp / "out.txt");
        std::string line;
        for (const auto& a : c.args) line += " " + a;
        EXPECT_EQ(status, 2) << line << "\n" << text;
        EXPECT_TRUE(contains(text, "stratadem trishear: error: ")) << line << "\n" << text;
        for (const auto& s : c.says) EXPECT_TRUE(contains(text, s)) << line << ": no '" << s << "' in\n" << text;
    }
    EXPECT_FALSE(fs::exists(tmp / "run/trishear.json"));
    EXPECT_FALSE(fs::exists(tmp / "empty/trishear.json"));
}

TEST(TrishearEnsemble, MembersAreFittedOnceAndGiveTheTrishearRows)
{
    TempDir tmp("stratadem-trishear-ensemble");
    const std::string scene = testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml");
    // two finished, analysed members (no config.resolved.toml: nothing to compare): seed 1 reached 250 m, seed 2
    // only 200 m (every default target beyond it)
    auto make = [&](const std::string& ens) {
        write_synthetic_run(ens + "/members/seed-1");
        write_synthetic_run(ens + "/members/seed-2", 200);
        for (const char* m : {"/members/seed-1", "/members/seed-2"})
            std::ofstream(ens + m + "/log.txt") << "done: synthetic\n";
    };
    const std::string a = tmp / "a", b = tmp / "b";
    make(a);
    make(b);
    const auto t0 = std::chrono::steady_clock::now();
    const auto [status, text] =
        testing::run_stratadem_capture({"ensemble", scene, "--seeds", "2", "--out", a}, tmp / "out.txt");
    std::printf("[ trishear ] ensemble of two synthetic members: %.1f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_EQ(status, 0) << text;
    EXPECT_TRUE(contains(text, "ensemble: ran 0, analysed 0, reused 2 of 2 members")) << text;
    EXPECT_TRUE(contains(text, "ensemble: seed 1: trishear: note: target 500 m is beyond the run")) << text;
    EXPECT_TRUE(contains(text, "ensemble: seed 1: trishear fit at 250 m (P/S ")) << text;
    EXPECT_TRUE(contains(text, "ensemble: seed 2: no trishear fit: ")) << text;
    EXPECT_TRUE(contains(text, "the run's last snapshot entry is at 200 m of slip")) << text;
    ASSERT_TRUE(fs::is_regular_file(a + "/members/seed-1/trishear.json"));
    EXPECT_FALSE(fs::exists(a + "/members/seed-2/trishear.json"));
    EXPECT_FALSE(fs::exists(a + "/members/seed-1/figures"));  // figures are the command's
    const std::vector<TrishearFitSummary> fits = read_trishear_file(a + "/members/seed-1/trishear.json");
    ASSERT_EQ(fits.size(), 1u);
    EXPECT_NEAR(fits[0].ps, 2.0, 0.2);
    EXPECT_NEAR(fits[0].apical_deg, 60.0, 3.0);
    EXPECT_NEAR(fits[0].dip_deg, 70.0, 1.0);  // searched: no --fix-dip in an ensemble

    const std::string ensemble_json = testing::read_text_file(a + "/ensemble.json");
    const auto e = nlohmann::json::parse(ensemble_json);
    const auto& at = e["at_slip"][0];
    ASSERT_EQ(at["slip_m"], 250.0);
    const struct {
        const char* key;
        double value;
    } rows[] = {{"trishear_ps", fits[0].ps},
                {"trishear_apical_deg", fits[0].apical_deg},
                {"trishear_dip_deg", fits[0].dip_deg},
                {"trishear_misfit_m", fits[0].misfit_m}};
    for (const auto& r : rows) {
        EXPECT_TRUE(e["definitions"].contains(r.key)) << r.key;
        const auto& st = at["metrics"][r.key];
        EXPECT_EQ(st["n"], 1) << r.key;
        EXPECT_EQ(st["missing"], 1) << r.key;  // seed 2
        EXPECT_EQ(st["values"][0].get<double>(), r.value) << r.key;
        EXPECT_TRUE(st["values"][1].is_null()) << r.key;
        EXPECT_EQ(e["at_slip"][1]["metrics"][r.key]["n"], 0) << r.key;  // 500 m: no member got there
    }
    EXPECT_TRUE(contains(testing::read_text_file(a + "/ensemble.md"), "| trishear_ps | 1 | 1 |"));

    // a rerun fits nothing again
    const auto written = fs::last_write_time(a + "/members/seed-1/trishear.json");
    const auto [status2, text2] =
        testing::run_stratadem_capture({"ensemble", scene, "--seeds", "2", "--out", a}, tmp / "out2.txt");
    ASSERT_EQ(status2, 0) << text2;
    EXPECT_FALSE(contains(text2, "seed 1: trishear")) << text2;
    EXPECT_EQ(fs::last_write_time(a + "/members/seed-1/trishear.json"), written);
    EXPECT_EQ(testing::read_text_file(a + "/ensemble.json"), ensemble_json);

    // --no-trishear: no fit, no trishear rows
    const auto [status3, text3] = testing::run_stratadem_capture(
        {"ensemble", scene, "--seeds", "2", "--out", b, "--no-trishear"}, tmp / "out3.txt");
    ASSERT_EQ(status3, 0) << text3;
    EXPECT_FALSE(contains(text3, "trishear fit")) << text3;
    EXPECT_FALSE(contains(text3, "trishear: note")) << text3;
    EXPECT_FALSE(fs::exists(b + "/members/seed-1/trishear.json"));
    EXPECT_FALSE(contains(testing::read_text_file(b + "/ensemble.json"), "trishear_"));
}

}  // namespace
}  // namespace stratadem
