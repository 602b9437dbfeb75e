// Structural metrics (repro/): horizons, dips, monocline widths, offsets, growth thickness and particle
// strain on synthetic inputs with known answers; the analyse command end to end on a synthetic run.
#include "core/io/atomic_file.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/snapshot_io.hpp"
#include "core/render/strain_map.hpp"
#include "experiments/commands/analyse.hpp"
#include "repro/bonded_blocks.hpp"
#include "repro/horizons.hpp"
#include "repro/metrics.hpp"
#include "tests/support/layered_pack.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace stratadem;
using stratadem::testing::layered_pack;

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double rad)
{
    return rad * 180.0 / kPi;
}

//! Bin centres 10, 30, ... over [0, 6000] (w = 20 m).
std::vector<double> grid(double w = 20.0, double width = 6000.0)
{
    std::vector<double> x;
    for (double c = 0.5 * w; c < width; c += w) x.push_back(c);
    return x;
}

//! A fault far outside the section: no fault window, nothing is ever offset.
FaultTrace no_fault()
{
    FaultTrace f;
    f.tip_x = -1e7;
    return f;
}

HorizonOptions bins20()
{
    HorizonOptions o;
    o.bin_width = 20.0;
    return o;
}

double tanh_profile(double x, double z0, double a, double xc, double w)
{
    return z0 - 0.5 * a * std::tanh((x - xc) / w);
}

//! Vertical-shear monocline: every disc moves down by (A/2)(1 + tanh((x - xc) / w)).
void fold(Frame& f, double a, double xc, double w)
{
    for (std::size_t i = 0; i < f.x.size(); ++i) f.y[i] -= 0.5 * a * (1.0 + std::tanh((f.x[i] - xc) / w));
}

//! Bonds between neighbours of one row of a layered_pack (consecutive ids at the same height and layer).
void bond_rows(Frame& f)
{
    for (std::size_t i = 0; i + 1 < f.x.size(); ++i)
        if (f.y[i + 1] == f.y[i] && f.layer[i + 1] == f.layer[i]) {
            f.bond_a.push_back(f.id[i]);
            f.bond_b.push_back(f.id[i + 1]);
            f.bond_broken.push_back(0);
        }
}

//! Breaks the bonds of layer `layer` (-1: every layer) whose two discs lie on either side of the line
//! x = tip_x - y cot(dip) (the fault's up-dip projection).
void break_bonds_along(Frame& f, double tip_x, double dip_deg, int layer)
{
    for (std::size_t b = 0; b < f.bond_a.size(); ++b) {
        const auto i = static_cast<std::size_t>(f.bond_a[b]), j = static_cast<std::size_t>(f.bond_b[b]);  // id = slot
        const double x = tip_x - 0.5 * (f.y[i] + f.y[j]) / std::tan(dip_deg * kPi / 180.0);
        if ((layer < 0 || f.layer[i] == layer) && (f.x[i] - x) * (f.x[j] - x) < 0) f.bond_broken[b] = 1;
    }
}

//! Bonds every pair of discs of one layer whose gap is below `tolerance` (a lattice-solid bonding).
void bond_touching(Frame& f, double tolerance)
{
    for (std::size_t i = 0; i < f.x.size(); ++i)
        for (std::size_t j = i + 1; j < f.x.size(); ++j)
            if (f.layer[i] == f.layer[j] &&
                std::hypot(f.x[i] - f.x[j], f.y[i] - f.y[j]) - f.radius[i] - f.radius[j] < tolerance) {
                f.bond_a.push_back(f.id[i]);
                f.bond_b.push_back(f.id[j]);
                f.bond_broken.push_back(0);
            }
}

std::vector<GroupBlocks> blocks_of_layers(const Frame& f)
{
    int layers = 0;
    const std::vector<int> group = free_element_layers(f, layers);
    return bonded_blocks(f, group, layers);
}

using stratadem::testing::TempDir;

}  // namespace

TEST(Metrics, RunningMedianSkipsNanAndRespectsBarrier)
{
    const double nan = metrics_nan;
    const std::vector<double> v{1, 9, 2, nan, 3, 100, 4, 5};
    const std::vector<double> m = running_median(v, 5);
    EXPECT_DOUBLE_EQ(m[0], 1.0);    // an end bin keeps its value (window shrunk to 1)
    EXPECT_DOUBLE_EQ(m[1], 2.0);    // {1, 9, 2}
    EXPECT_DOUBLE_EQ(m[2], 2.5);    // {1, 9, 2, NaN, 3}: even count -> mean of the middle two
    EXPECT_TRUE(std::isnan(m[3]));  // a dropped bin stays dropped
    EXPECT_DOUBLE_EQ(m[5], 4.5);    // bins 3..7 = {NaN, 3, 100, 4, 5}: the outlier does not pull it
    const std::vector<double> b = running_median(v, 5, 4);  // bins < 4 and >= 4 never mix
    EXPECT_DOUBLE_EQ(b[2], 5.5);                            // {9, 2, NaN}: bin 3 is the last before the barrier
    EXPECT_DOUBLE_EQ(b[4], 3.0);                            // first bin after the barrier: kept
    EXPECT_DOUBLE_EQ(b[5], 4.0);                            // {3, 100, 4}
    EXPECT_DOUBLE_EQ(b[7], 5.0);
}

TEST(Metrics, KinkedLineHasItsKnownDips)
{
    const std::vector<double> x = grid();
    std::vector<double> z;
    const double t = std::tan(20.0 * kPi / 180.0);
    for (const double c : x) z.push_back(c < 3000 ? 1000.0 : 1000.0 - t * (c - 3000.0));
    const Horizon h = make_horizon(x, z, no_fault(), bins20());
    EXPECT_FALSE(h.offset);
    MetricOptions o;
    const std::vector<double> dip = horizon_dips_deg(h, o.dip_half_bins);
    int checked = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (std::fabs(x[i] - 3000.0) < 100.0 || std::isnan(dip[i])) continue;  // the kink and its neighbours
        EXPECT_NEAR(dip[i], x[i] < 3000 ? 0.0 : -20.0, 1e-9) << "x = " << x[i];
        ++checked;
    }
    EXPECT_GT(checked, 250);
    // regional dip: median over both 1 km far fields = half at 0, half at -20 -> between
    const HorizonMetrics m = horizon_metrics(h, o);
    EXPECT_GE(m.regional_dip_deg, -20.0);
    EXPECT_LE(m.regional_dip_deg, 0.0);
    EXPECT_NEAR(m.limb_dip_max_deg, std::fabs(-20.0 - m.regional_dip_deg), 1e-9);
}

TEST(Metrics, TanhMonoclineWidthAndLimbDip)
{
    const double a = 400, xc = 3000, w = 300;
    const std::vector<double> x = grid();
    std::vector<double> z;
    for (const double c : x) z.push_back(tanh_profile(c, 2000, a, xc, w));
    const Horizon h = make_horizon(x, z, no_fault(), bins20());
    MetricOptions o;
    const HorizonMetrics m = horizon_metrics(h, o);
    const double limb = deg(std::atan(a / (2 * w)));  // 33.69 deg
    EXPECT_NEAR(m.regional_dip_deg, 0.0, 1e-4);
    // centred difference over 4 bins (80 m) slightly underestimates the peak slope: tanh(d)/d, d = 40/300
    EXPECT_NEAR(m.limb_dip_max_deg, limb, 0.3);
    EXPECT_NEAR(m.limb_x, xc, 20.0);
    EXPECT_LT(m.limb_dip_p95_deg, m.limb_dip_max_deg + 1e-9);
    for (const auto& [t, width] : m.widths) {
        const double exact = tanh_zone_width(a, w, 0.0, t);  // 2 w acosh(sqrt(A / (2 w tan t)))
        EXPECT_NEAR(exact, 2 * w * std::acosh(std::sqrt(a / (2 * w * std::tan(t * kPi / 180.0)))), 1e-6);
        EXPECT_NEAR(width, exact, 2 * 20.0) << "threshold " << t;  // within two bins
    }
    EXPECT_NEAR(m.monocline.x0 + m.monocline.x1, 2 * xc, 2 * 20.0);  // centred on the monocline
    EXPECT_GT(m.limb_dip_mean_deg, 3.0);
    EXPECT_LT(m.limb_dip_mean_deg, limb);
    // the tanh model recovers the profile
    ASSERT_TRUE(m.fit.ok);
    EXPECT_TRUE(m.fit.significant);
    EXPECT_NEAR(m.fit.amplitude, a, 0.01 * a);
    EXPECT_NEAR(m.fit.w, w, 0.01 * w);
    EXPECT_NEAR(m.fit.x_c, xc, 2.0);
    EXPECT_NEAR(m.fit.limb_dip_deg, limb, 0.2);
    EXPECT_NEAR(m.fit.width_m, tanh_zone_width(a, w, 0.0, 3.0), 0.01 * tanh_zone_width(a, w, 0.0, 3.0));
    EXPECT_LT(m.fit.rms, 0.5);
}

TEST(Metrics, WideningRegression)
{
    const WideningFit up = fit_widening({500, 1000, 1500, 2000}, {400, 600, 800, 1000});
    EXPECT_EQ(up.n, 4);
    EXPECT_NEAR(up.slope, 0.4, 1e-12);
    EXPECT_NEAR(up.intercept, 200, 1e-9);
    EXPECT_NEAR(up.r, 1.0, 1e-12);
    EXPECT_TRUE(up.widens_upward);
    const WideningFit down = fit_widening({500, 1000, 1500, 0}, {900, 700, 500, 0});  // zero width: no monocline
    EXPECT_EQ(down.n, 3);
    EXPECT_LT(down.slope, 0);
    EXPECT_FALSE(down.widens_upward);
}

TEST(Metrics, SteppedHorizonIsOffset)
{
    const std::vector<double> x = grid();
    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 200;
    for (const double step : {200.0, 30.0}) {
        std::vector<double> z;
        for (const double c : x) z.push_back(c < 2800 ? 1000.0 : 1000.0 - step);
        const Horizon h = make_horizon(x, z, fault, bins20());
        MetricOptions o;
        const HorizonMetrics m = horizon_metrics(h, o);
        if (step > 2 * 2 * 20.0) {  // threshold 2 (2 R̄) = 40 m
            EXPECT_TRUE(h.offset);
            EXPECT_TRUE(h.jumped);
            EXPECT_NEAR(h.jump, step, 1e-9);
            EXPECT_NEAR(h.split_x, 2800, 1e-9);
            EXPECT_NEAR(m.throw_m, step, 1e-9);
            EXPECT_NEAR(h.z_fault_fw, 1000, 1e-9);
            // no dip is taken across the fault: both sides are flat
            EXPECT_NEAR(m.limb_dip_max_deg, 0.0, 1e-9);
            EXPECT_EQ(m.width_m, 0.0);
            EXPECT_EQ(m.syncline_width_m, 0.0);
            EXPECT_EQ(m.anticline_width_m, 0.0);
        } else {
            EXPECT_FALSE(h.offset);
            EXPECT_NEAR(h.jump, step, 1e-9);
            EXPECT_GT(m.limb_dip_max_deg, 10.0);  // a small step reads as a steep, narrow limb
        }
    }
}

TEST(Metrics, BedDipAtTheFaultUpturnedAndTurnedDown)
{
    // a flat footwall at 1500 m cut at x = 3000; the hanging wall rises (upturn) or falls (turned down)
    // at 15 deg over the 500 m next to the fault and is flat at 1000 m beyond; both far fields are flat
    const std::vector<double> x = grid();
    const double t = std::tan(15.0 * kPi / 180.0);
    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 200;
    for (const double sign : {1.0, -1.0}) {
        std::vector<double> z;
        for (const double c : x) z.push_back(c < 3000 ? 1500.0 : 1000.0 + sign * t * std::max(0.0, 3500.0 - c));
        const Horizon h = make_horizon(x, z, fault, bins20());
        ASSERT_TRUE(h.offset);
        ASSERT_NEAR(h.split_x, 3000, 1e-9);
        const MetricOptions o;
        const HorizonMetrics m = horizon_metrics(h, o);
        EXPECT_NEAR(m.regional_dip_deg, 0.0, 1e-9);
        // bins 3050 ... 3490 have a dip (the first two HW bins lack i - h on their side): 21 of them at
        // exactly 15 deg and the two at the corner at 13.2 and 9.5 deg -> mean 14.68
        const double d = hw_fault_dip_deg(h, m, h.split_x, o.fault_dip_reach);
        EXPECT_NEAR(d, sign * 14.68, 0.02);
        // a window that starts beyond the ramp sees the flat part only; one past the section sees nothing
        EXPECT_NEAR(hw_fault_dip_deg(h, m, 3600.0, 300.0), 0.0, 1e-9);
        EXPECT_TRUE(std::isnan(hw_fault_dip_deg(h, m, 7000.0, 500.0)));
    }
}

TEST(Metrics, RegionalHeightOfALayerWhoseFootwallEndHasMoved)
{
    // present from x = 1500 m only (its footwall end slid towards the fault), at 2000 m over the footwall
    // and 1400 m over the hanging wall: the regional height is its own footwall end's, not the HW's
    const std::vector<double> x = grid();
    FaultTrace fault;
    fault.tip_x = 3125;
    std::vector<double> z;
    for (const double c : x) z.push_back(c < 1500 ? metrics_nan : tanh_profile(c, 1700, 600, 3000, 200));
    EXPECT_NEAR(make_horizon(x, z, fault, bins20()).z_ref, 2000.0, 0.1);  // the tanh tail: 1999.97
    // a layer that starts too close to the fault is taken as a hanging-wall layer, as before
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] < 2500) z[i] = metrics_nan;
    EXPECT_NEAR(make_horizon(x, z, fault, bins20()).z_ref, 1400.0, 0.1);
}

TEST(Metrics, BreachedMonoclineSynclineAndAnticline)
{
    // a tanh monocline cut at its centre by a 150 m step: the FW keeps the upper (anticlinal) half,
    // the HW the lower (synclinal) half; each zone is measured from the fault
    const double a = 400, xc = 3000, w = 300;
    const std::vector<double> x = grid();
    std::vector<double> z;
    for (const double c : x) z.push_back(tanh_profile(c, 2000, a, xc, w) - (c >= xc ? 150.0 : 0.0));
    FaultTrace fault;
    fault.tip_x = 3100;
    fault.slip = 300;
    const Horizon h = make_horizon(x, z, fault, bins20());
    ASSERT_TRUE(h.offset);
    EXPECT_NEAR(h.split_x, xc, 1e-9);
    const MetricOptions o;
    const HorizonMetrics m = horizon_metrics(h, o);
    const double half = 0.5 * tanh_zone_width(a, w, 0.0, o.threshold_deg);
    EXPECT_NEAR(m.syncline_width_m, half, 2 * 20.0);
    EXPECT_NEAR(m.anticline_width_m, half, 2 * 20.0);
    EXPECT_NEAR(m.width_m, 2 * half, 4 * 20.0);
    EXPECT_FALSE(m.fit.ok);  // no tanh model across a fault
}

TEST(Metrics, NoisyHorizonsWithinTolerances)
{
    // noise of sigma = 3 m per bin (about a quarter of a radius at paper resolution)
    const double a = 400, xc = 3000, w = 300, sigma = 3.0;
    const std::vector<double> x = grid();
    std::mt19937 rng(12345);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<double> z, zs;
    for (const double c : x) {
        z.push_back(tanh_profile(c, 2000, a, xc, w) + noise(rng));
        zs.push_back((c < 2800 ? 1000.0 : 800.0) + noise(rng));
    }
    MetricOptions o;
    const HorizonMetrics m = horizon_metrics(make_horizon(x, z, no_fault(), bins20()), o);
    const double limb = deg(std::atan(a / (2 * w)));
    EXPECT_NEAR(m.regional_dip_deg, 0.0, 1.0);
    EXPECT_NEAR(m.limb_dip_max_deg, limb, 4.0);
    EXPECT_NEAR(m.limb_dip_p95_deg, limb, 6.0);
    EXPECT_NEAR(m.width_m, tanh_zone_width(a, w, 0.0, 3.0), 0.25 * tanh_zone_width(a, w, 0.0, 3.0));
    ASSERT_TRUE(m.fit.ok);
    EXPECT_NEAR(m.fit.amplitude, a, 0.03 * a);
    EXPECT_NEAR(m.fit.w, w, 0.05 * w);
    EXPECT_NEAR(m.fit.limb_dip_deg, limb, 1.0);
    EXPECT_NEAR(m.fit.width_m, tanh_zone_width(a, w, 0.0, 3.0), 0.05 * tanh_zone_width(a, w, 0.0, 3.0));
    EXPECT_NEAR(m.fit.rms, sigma, 1.5);

    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 200;
    const Horizon hs = make_horizon(x, zs, fault, bins20());
    EXPECT_TRUE(hs.offset);
    EXPECT_NEAR(hs.jump, 200, 10);
    EXPECT_NEAR(hs.split_x, 2800, 20);
    // pure noise on a flat horizon: never offset, small dips
    std::vector<double> flat;
    for (std::size_t i = 0; i < x.size(); ++i) flat.push_back(1000 + noise(rng));
    const Horizon hf = make_horizon(x, flat, fault, bins20());
    EXPECT_FALSE(hf.offset);
    const HorizonMetrics mf = horizon_metrics(hf, o);
    EXPECT_LT(mf.limb_dip_p95_deg, 6.0);
    EXPECT_FALSE(mf.fit.significant);
}

TEST(Metrics, GrowthThicknessRatiosAndExpansionIndex)
{
    const std::vector<double> x = grid();
    std::vector<double> base, top;
    for (const double c : x) {
        base.push_back(0.0);
        // FW 50 m; HW thinning towards the fault: 200 m at the fault rising to 400 m at 1.5 km
        top.push_back(c < 3000 ? 50.0 : (c < 4500 ? 200.0 + 200.0 * (c - 3000) / 1500.0 : 400.0));
    }
    FaultTrace fault;
    fault.tip_x = 3000;  // unbroken base at z_ref 0: the fault is at the tip
    HorizonOptions ho = bins20();
    ho.smooth_bins = 1;
    const Horizon b = make_horizon(x, base, fault, ho), t = make_horizon(x, top, fault, ho);
    const GrowthMetrics g = growth_metrics(1, b, t, MetricOptions{});
    EXPECT_NEAR(g.fault_x, 3000, 1e-9);
    EXPECT_NEAR(g.t_ff, 400, 1e-9);
    EXPECT_NEAR(g.t_min, 200 + 200 * 10 / 1500.0, 1e-9);  // first HW bin centre at 3010
    EXPECT_NEAR(g.t_min_ratio, g.t_min / 400, 1e-12);
    EXPECT_NEAR(g.t_max_ratio, (200 + 200 * 1490 / 1500.0) / 400, 1e-9);
    EXPECT_NEAR(g.t_hw, 300, 1e-6);
    EXPECT_NEAR(g.t_fw, 50, 1e-9);
    EXPECT_NEAR(g.expansion_index, 6.0, 1e-6);
}

TEST(Metrics, GrowthFaultIgnoresAFarStepOfPatchyFootwallGrowth)
{
    // the package's base is offset at a 100 m step at x = 1500 (the edge of a patch of footwall growth, far
    // from the fault at 3000); the thickness is that of GrowthThicknessRatiosAndExpansionIndex
    const std::vector<double> x = grid();
    std::vector<double> base, top;
    for (const double c : x) {
        base.push_back(c < 1500 ? 2000.0 : 2100.0);
        top.push_back(base.back() + (c < 3000 ? 50.0 : (c < 4500 ? 200.0 + 200.0 * (c - 3000) / 1500.0 : 400.0)));
    }
    FaultTrace fault;
    fault.tip_x = 3000;
    fault.slip = 500;
    HorizonOptions ho = bins20();
    ho.smooth_bins = 1;
    const Horizon b = make_horizon(x, base, fault, ho), t = make_horizon(x, top, fault, ho);
    ASSERT_TRUE(b.offset);
    ASSERT_NEAR(b.split_x, 1500, 20);

    const GrowthMetrics own = growth_metrics(1, b, t, MetricOptions{});  // no pregrowth trace: the base's step
    EXPECT_NEAR(own.fault_x, 1500, 20);
    EXPECT_FALSE(own.fault_from_pregrowth);

    const GrowthMetrics g = growth_metrics(1, b, t, MetricOptions{}, 3000.0);
    EXPECT_TRUE(g.fault_from_pregrowth);
    EXPECT_NEAR(g.fault_x, 3000, 1e-9);
    EXPECT_NEAR(g.t_ff, 400, 1e-9);
    EXPECT_NEAR(g.t_min, 200 + 200 * 10 / 1500.0, 1e-9);
    EXPECT_NEAR(g.t_max_ratio, (200 + 200 * 1490 / 1500.0) / 400, 1e-9);
    EXPECT_NEAR(g.expansion_index, 6.0, 1e-6);

    // a step within growth_fault_reach (500 m) of the pregrowth's trace is the package's own fault
    const GrowthMetrics near = growth_metrics(1, b, t, MetricOptions{}, 1900.0);
    EXPECT_FALSE(near.fault_from_pregrowth);
    EXPECT_NEAR(near.fault_x, b.split_x, 1e-9);
}

TEST(Metrics, StrainFitOnAffineFieldIsExact)
{
    const double e[4] = {0.1, 0.3, -0.05, 0.02};  // du_x/dX, du_x/dY, du_y/dX, du_y/dY
    const double t[2] = {5.0, -2.0};
    std::vector<double> X, Y, ux, uy;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-50.0, 50.0);
    for (int i = 0; i < 9; ++i) {
        X.push_back(1000 + u(rng));
        Y.push_back(300 + u(rng));
        ux.push_back(t[0] + e[0] * X.back() + e[1] * Y.back());
        uy.push_back(t[1] + e[2] * X.back() + e[3] * Y.back());
    }
    double fe[4], ft[2];
    ASSERT_TRUE(fit_displacement_gradient(X, Y, ux, uy, fe, ft));
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(fe[k], e[k], 1e-12);
    EXPECT_NEAR(ft[0], t[0], 1e-9);
    EXPECT_NEAR(ft[1], t[1], 1e-9);
    // collinear points: degenerate
    EXPECT_FALSE(fit_displacement_gradient({0, 1, 2, 3}, {0, 1, 2, 3}, {0, 0, 0, 0}, {0, 0, 0, 0}, fe, ft));

    // measures: simple shear g gives gamma_max = g sqrt(1 + g^2 / 4), no dilatation
    const StrainMeasures ss = strain_measures(0.0, 0.5, 0.0, 0.0);
    EXPECT_NEAR(ss.gamma_max, 0.5 * std::sqrt(1 + 0.25 / 4), 1e-12);
    EXPECT_NEAR(ss.dilatation, 0.0, 1e-12);
    EXPECT_NEAR(ss.lambda1 * ss.lambda2, 1.0, 1e-12);
    // isotropic 10 % stretch: no shear, dilatation 1.1^2 - 1
    const StrainMeasures iso = strain_measures(0.1, 0.0, 0.0, 0.1);
    EXPECT_NEAR(iso.gamma_max, 0.0, 1e-12);
    EXPECT_NEAR(iso.dilatation, 0.21, 1e-12);
    EXPECT_NEAR(iso.e1, 0.1, 1e-12);
    // a rigid rotation strains nothing
    const double c = std::cos(0.3), s = std::sin(0.3);
    const StrainMeasures rot = strain_measures(c - 1, -s, s, c - 1);
    EXPECT_NEAR(rot.gamma_max, 0.0, 1e-12);
    EXPECT_NEAR(rot.dilatation, 0.0, 1e-12);
    EXPECT_NEAR(rot.rotation_deg, deg(0.3), 1e-9);

    // particles: the affine map gives the exact strain at every particle with enough neighbours
    const Frame a = layered_pack(600, 300);
    Frame b = a;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
        b.x[i] = a.x[i] + t[0] + e[0] * a.x[i] + e[1] * a.y[i];
        b.y[i] = a.y[i] + t[1] + e[2] * a.x[i] + e[3] * a.y[i];
    }
    b.id.push_back(999999);  // a particle only in the later frame is ignored
    for (auto* v : {&b.x, &b.y, &b.radius}) v->push_back(1.0);
    b.layer.push_back(0), b.package.push_back(0), b.body.push_back(-1), b.material.push_back(0);
    b.vx.push_back(0), b.vy.push_back(0);
    const StrainMeasures exact = strain_measures(e[0], e[1], e[2], e[3]);
    const StrainField f = particle_strain(a, b, StrainOptions{});
    ASSERT_EQ(f.id.size(), a.id.size());
    EXPECT_NEAR(f.radius, 40.0, 1e-9);  // 4 mean radii
    int defined = 0;
    for (std::size_t i = 0; i < f.id.size(); ++i) {
        if (std::isnan(f.gamma[i])) {
            EXPECT_LT(f.neighbours[i], 6);
            continue;
        }
        ++defined;
        EXPECT_NEAR(f.gamma[i], exact.gamma_max, 1e-9);
        EXPECT_NEAR(f.dilatation[i], exact.dilatation, 1e-9);
    }
    EXPECT_GE(defined, static_cast<int>(f.id.size()) - 4);  // hex pack: >= 6 neighbours within 4 r but in corners
}

TEST(Metrics, HorizonsFromParticles)
{
    Frame f = layered_pack();
    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 0;
    HorizonOptions ho;
    const MetricOptions mo;
    {
        const std::vector<Horizon> hs = extract_horizons(f, fault, ho);
        ASSERT_GE(hs.size(), 9u);
        EXPECT_NEAR(hs[0].bin_width, 20.0, 1e-9);  // 2 R̄
        for (const Horizon& h : hs) {
            EXPECT_FALSE(h.offset) << h.layer;
            EXPECT_EQ(h.components, 1) << h.layer;
            EXPECT_NEAR(h.z_ref, 100.0 * (h.layer + 1), 20.0) << h.layer;  // the top row's tops
        }
    }
    fold(f, 300, 3000, 400);
    FrameMetrics fm = frame_metrics(f, fault, ho, mo);
    int checked = 0;
    for (std::size_t k = 0; k < fm.horizons.size(); ++k) {
        const HorizonMetrics& m = fm.metrics[k];
        EXPECT_FALSE(fm.horizons[k].offset);
        ASSERT_TRUE(m.fit.ok);
        EXPECT_NEAR(m.fit.amplitude, 300, 30) << k;
        EXPECT_NEAR(m.fit.w, 400, 60) << k;
        EXPECT_NEAR(m.fit.limb_dip_deg, deg(std::atan(300.0 / 800.0)), 3.0) << k;
        EXPECT_NEAR(m.limb_dip_max_deg, deg(std::atan(300.0 / 800.0)), 6.0) << k;
        ++checked;
    }
    EXPECT_GE(checked, 9);
    EXPECT_FALSE(fm.top_pregrowth_offset);
    EXPECT_EQ(fm.tip_height, 0.0);
    EXPECT_EQ(fm.tip_layer, -1);

    // the hanging wall (x > 3000) drops 250 m: every layer (100 m thick) is cut
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.x[i] > 3000) f.y[i] -= 250;
    fault.slip = 250;
    fm = frame_metrics(f, fault, ho, mo);
    for (std::size_t k = 0; k < fm.horizons.size(); ++k) {
        const Horizon& h = fm.horizons[k];
        EXPECT_TRUE(h.offset) << h.layer;
        EXPECT_TRUE(h.jumped) << h.layer;
        EXPECT_TRUE(h.disconnected) << h.layer;
        EXPECT_NEAR(h.split_x, 3000, 20.0) << h.layer;
        EXPECT_GT(fm.metrics[k].throw_m, 250 - 40) << h.layer;  // the fold's own relief adds to the step
    }
    EXPECT_TRUE(fm.top_pregrowth_offset);
    EXPECT_EQ(fm.tip_layer, fm.horizons[fm.top_pregrowth].layer);
    EXPECT_NEAR(fm.tip_height, fm.horizons[fm.top_pregrowth].z_ref, 1e-9);

    // mirrored run: the same metrics once the frame is mirrored into the canonical frame
    Frame left = f;
    mirror_frame_x(left, 3000);  // hanging wall now on the left
    mirror_frame_x(left, 3000);  // ... and back to canonical
    const FrameMetrics fm2 = frame_metrics(left, fault, ho, mo);
    ASSERT_EQ(fm2.metrics.size(), fm.metrics.size());
    for (std::size_t k = 0; k < fm.metrics.size(); ++k)
        EXPECT_NEAR(fm2.metrics[k].limb_dip_max_deg, fm.metrics[k].limb_dip_max_deg, 1e-9);
}

TEST(Metrics, LayerEndsApartAlsoWhenItsPiecesAreSmall)
{
    // the top layer (900-1000 m) cracked at x = 1000 and 2000 and cut at 3000 (its HW half 250 m lower):
    // four pieces, none but the HW one of 20 % -> not `disconnected`, but its two ends are apart
    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 200;
    Frame f = layered_pack(6000, 1000, 10, 100);
    EXPECT_FALSE(extract_horizons(f, fault, bins20()).back().ends_apart);  // intact
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        if (f.layer[i] != 9) continue;
        if (std::fabs(f.x[i] - 1000) < 30 || std::fabs(f.x[i] - 2000) < 30) f.body[i] = 0;  // cracks
        if (f.x[i] > 3000) f.y[i] -= 250;
    }
    const Horizon h = extract_horizons(f, fault, bins20()).back();
    EXPECT_EQ(h.layer, 9);
    EXPECT_GE(h.components, 4);
    EXPECT_FALSE(h.disconnected);
    EXPECT_TRUE(h.ends_apart);
}

TEST(Metrics, BondedBlocksOfALayerAreItsBondComponents)
{
    Frame f = layered_pack(600, 300, 10, 100);    // layers 0, 1, 2 of 100 m, hexagonal: neighbours touch
    for (std::size_t i = 0; i < f.x.size(); ++i)  // a joint 1 m wide through layer 2 at x = 300 m
        if (f.layer[i] == 2 && f.x[i] > 300.0) f.x[i] += 1.0;
    for (int k = 0; k < 3; ++k) {  // three grains in layer 1, 0.05 m apart: too few for a block
        f.x.push_back(2000.0 + 20.05 * k), f.y.push_back(150.0), f.radius.push_back(10.0), f.layer.push_back(1);
        f.package.push_back(0), f.body.push_back(-1), f.material.push_back(0);
        f.id.push_back(static_cast<std::int64_t>(f.id.size()));
    }
    f.vx.assign(f.x.size(), 0.0), f.vy.assign(f.x.size(), 0.0);
    EXPECT_EQ(blocks_of_layers(f)[0].blocks, 0);  // no bonds: loose grains only
    bond_touching(f, 0.1);
    std::vector<GroupBlocks> b = blocks_of_layers(f);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b[0].blocks, 1);
    EXPECT_EQ(b[1].blocks, 1);  // the pack, not the three grains bonded to each other
    EXPECT_EQ(b[2].blocks, 2);  // no bond across the joint: two blocks joined by contact only
    EXPECT_EQ(b[1].elements, std::count(f.layer.begin(), f.layer.end(), 1));
    int layers = 0;
    const std::vector<int> group = free_element_layers(f, layers);
    EXPECT_EQ(bonded_blocks(f, group, layers, 3)[1].blocks, 2);  // blocks of 3 elements or more
    EXPECT_EQ(bonded_blocks_summary(b),
              "bonded blocks of 5+ elements: one in 2 of 3 layers; layer 2: 2 (joined by contacts only, "
              "across gaps above the bond tolerance)");

    // breaking the bonds across x = 205 m (between centres) splits layer 0; bonds between layers never join blocks
    for (std::size_t k = 0; k < f.bond_a.size(); ++k) {
        const auto i = static_cast<std::size_t>(f.bond_a[k]), j = static_cast<std::size_t>(f.bond_b[k]);
        if (f.layer[i] == 0 && (f.x[i] - 205.0) * (f.x[j] - 205.0) < 0) f.bond_broken[k] = 1;
    }
    f.bond_a.push_back(0), f.bond_b.push_back(static_cast<std::int64_t>(f.x.size() - 10)), f.bond_broken.push_back(0);
    b = blocks_of_layers(f);
    EXPECT_EQ(b[0].blocks, 2);
    EXPECT_EQ(b[2].blocks, 2);

    Frame whole = layered_pack(600, 300, 10, 100);
    bond_touching(whole, 0.1);
    EXPECT_EQ(bonded_blocks_summary(blocks_of_layers(whole)),
              "bonded blocks of 5+ elements: one in each of the 3 layers");
}

TEST(Metrics, BrokenBondBandGrowsFromTheBasementFault)
{
    FaultTrace fault;
    fault.tip_x = 3125;
    fault.slip = 200;
    const MetricOptions mo;
    Frame f = layered_pack(6000, 1000, 10, 100);  // layers 0..9 of 100 m, rows 17.3 m apart
    EXPECT_FALSE(frame_metrics(f, fault, HorizonOptions{}, mo).bond_band.available);  // no bonds at all
    bond_rows(f);
    FrameMetrics fm = frame_metrics(f, fault, HorizonOptions{}, mo);
    ASSERT_EQ(fm.horizons.size(), 10u);
    ASSERT_EQ(fm.bonds.size(), fm.horizons.size());
    for (std::size_t k = 0; k < fm.bonds.size(); ++k) {
        int discs = 0, rows = 0;  // a row of m discs has m - 1 bonds
        for (std::size_t i = 0; i < f.x.size(); ++i)
            if (f.layer[i] == fm.horizons[k].layer) ++discs, rows += i == 0 || f.y[i] != f.y[i - 1];
        EXPECT_EQ(fm.bonds[k].bonds, discs - rows) << k;
        EXPECT_EQ(fm.bonds[k].broken, 0);
        EXPECT_EQ(fm.bonds[k].blocks, rows) << k;  // each row a chain of its own
    }
    EXPECT_TRUE(fm.bond_band.available);
    EXPECT_EQ(fm.bond_band.band_size, 0);
    EXPECT_TRUE(std::isnan(fm.bond_band.y));
    EXPECT_FALSE(fm.bond_band.at_top);

    // the lower five layers broken along the fault's projection: one bond a row, linked row to row
    for (int l = 0; l < 5; ++l) break_bonds_along(f, fault.tip_x, fault.dip_deg, l);
    fm = frame_metrics(f, fault, HorizonOptions{}, mo);
    EXPECT_EQ(fm.bond_band.band_size, fm.bond_band.broken);
    EXPECT_GT(fm.bond_band.y, 470.0);  // the top row of layer 4
    EXPECT_LT(fm.bond_band.y, 500.0);
    EXPECT_NEAR(fm.bond_band.x, fault.x_at(fm.bond_band.y), 20.0);
    EXPECT_FALSE(fm.bond_band.at_top);
    EXPECT_EQ(fm.bonds[0].in_band, fm.bonds[0].broken);
    EXPECT_EQ(fm.bonds[5].in_band, 0);

    // a cut far from the basement fault is no part of it; the same cut from the fault up reaches the top
    const int before = fm.bond_band.band_size;
    break_bonds_along(f, 5900, fault.dip_deg, -1);
    fm = frame_metrics(f, fault, HorizonOptions{}, mo);
    EXPECT_EQ(fm.bond_band.band_size, before);
    EXPECT_GT(fm.bond_band.broken, before);
    EXPECT_FALSE(fm.bond_band.at_top);
    for (int l = 5; l < 10; ++l) break_bonds_along(f, fault.tip_x, fault.dip_deg, l);
    fm = frame_metrics(f, fault, HorizonOptions{}, mo);
    EXPECT_TRUE(fm.bond_band.at_top);
    EXPECT_GT(fm.bond_band.y, 970.0);
    EXPECT_GT(fm.bonds[9].in_band, 0);
    EXPECT_LT(fm.bond_band.top_depth, 20.0);  // the top row's bond, below the surface at ~1000 m

    // with a surface depth, the top layer must break near its surface: rows below 950 m alone do not reach
    MetricOptions shallow = mo;
    shallow.bond_band_surface_depth = 30.0;
    EXPECT_TRUE(frame_metrics(f, fault, HorizonOptions{}, shallow).bond_band.at_top);
    for (std::size_t b = 0; b < f.bond_a.size(); ++b)
        if (f.y[static_cast<std::size_t>(f.bond_a[b])] > 950.0) f.bond_broken[b] = 0;
    const BondBand deep = frame_metrics(f, fault, HorizonOptions{}, shallow).bond_band;
    EXPECT_FALSE(deep.at_top);
    EXPECT_GT(deep.top_depth, 30.0);
    EXPECT_TRUE(frame_metrics(f, fault, HorizonOptions{}, mo).bond_band.at_top);  // anywhere in the layer

    // an intact layer in between (a gap of 100 m > 4 R̄ = 40 m) stops the band below it
    for (std::size_t b = 0; b < f.bond_a.size(); ++b)
        if (f.layer[static_cast<std::size_t>(f.bond_a[b])] == 2) f.bond_broken[b] = 0;
    fm = frame_metrics(f, fault, HorizonOptions{}, mo);
    EXPECT_FALSE(fm.bond_band.at_top);
    EXPECT_LT(fm.bond_band.y, 200.0);
    EXPECT_EQ(fm.bonds[3].in_band, 0);
}

TEST(Metrics, PregrowthSliverJoinsTheLayerBelow)
{
    Frame f = layered_pack(6000, 1030);  // the top rows above 1000 m form a partial layer 10
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.layer[i] == 10 && static_cast<long>(f.x[i] / 20) % 3 != 0) f.layer[i] = 9;  // a sliver
    FaultTrace fault;
    fault.tip_x = 3125;
    const std::vector<Horizon> hs = extract_horizons(f, fault, HorizonOptions{});
    ASSERT_FALSE(hs.empty());
    EXPECT_EQ(hs.back().layer, 9);
    ASSERT_EQ(hs.back().merged.size(), 1u);
    EXPECT_EQ(hs.back().merged[0], 10);
}

TEST(Metrics, StrainMapPng)
{
    TempDir dir;
    const std::vector<double> x{0, 100, 200}, y{0, 50, 0}, r{20, 20, 20}, g{0.0, 0.5, metrics_nan}, d{-0.1, 0, 0.1};
    const std::string png = (dir.path() / "s.png").string();
    StrainMapOptions o;
    o.width_px = 300;
    render_strain_map(x, y, r, g, d, png, o);
    EXPECT_TRUE(fs::exists(png));
    EXPECT_THROW(render_strain_map(x, y, r, g, {0.0}, png, o), std::invalid_argument);
    EXPECT_THROW(render_strain_map(x, y, r, g, d, (dir.path() / "s.jpg").string(), o), std::invalid_argument);
    EXPECT_EQ(gamma_colour(0.0, 1.0), 0xffffffu);
    EXPECT_EQ(dilatation_colour(0.0, 0.1), 0xffffffu);
    EXPECT_NE(dilatation_colour(-0.1, 0.1), dilatation_colour(0.1, 0.1));
}

TEST(Metrics, AnalyseCommand)
{
    TempDir dir;
    AnalyseOptions o;
    o.run_dir = (dir.path() / "absent").string();
    EXPECT_EQ(analyse_run_directory(o), ExitStatus::bad_input);
    const fs::path run = dir.path() / "run";
    fs::create_directories(run / "snapshots");
    fs::create_directories(run / "frames");
    o.run_dir = run.string();
    EXPECT_EQ(analyse_run_directory(o), ExitStatus::bad_input);  // no frames

    // a resolved configuration of the real scene, and synthetic frames on its geometry
    const SceneSpec spec =
        read_scene(std::string(STRATADEM_SOURCE_DIR) + "/experiments/fault_fold/flexural_slip_weak_growth.toml");
    write_file_atomically((run / "config.resolved.toml").string(), to_toml(spec));
    const double tip = spec.fault_fold.tip_x < 0 ? 0.5 * spec.fault_fold.width : spec.fault_fold.tip_x;
    Provenance p;
    p.scene_name = "synthetic";
    Frame f = layered_pack(6000, 1000, 20, 200);
    write_snapshot((run / "snapshots/snap_0000.h5").string(), f, p);
    for (int k = 1; k <= 3; ++k) {
        Frame g = f;
        g.slip = 25.0 * k;
        fold(g, g.slip * 0.94, tip - 200, 300);
        write_snapshot((run / ("frames/frame_000" + std::to_string(k - 1) + ".h5")).string(), g, p);
        if (k == 3) write_snapshot((run / "snapshots/snap_0001.h5").string(), g, p);  // same slip as frame 2
    }
    o.threshold_deg = 0;
    EXPECT_EQ(analyse_run_directory(o), ExitStatus::bad_input);  // bad threshold
    o.threshold_deg = 3;
    o.breach_torn_depth_m = -1;
    EXPECT_EQ(analyse_run_directory(o), ExitStatus::bad_input);  // bad torn depth
    EXPECT_FALSE(fs::exists(run / "metrics.json"));
    o.breach_torn_depth_m = 200;
    ::testing::internal::CaptureStdout();
    const ExitStatus status = analyse_run_directory(o);
    const std::string printed = ::testing::internal::GetCapturedStdout();
    ASSERT_EQ(status, ExitStatus::done);
    EXPECT_TRUE(fs::exists(run / "metrics.json"));
    EXPECT_TRUE(fs::exists(run / "figures" / "strain_0001.png"));
    EXPECT_NE(printed.find("metrics.json"), std::string::npos);
    std::ifstream in(run / "metrics.json");
    std::stringstream text;
    text << in.rdbuf();
    const std::string json = text.str();
    for (const char* key : {"\"format\": \"stratadem-metrics-1\"", "\"breach_slip_m\"", "\"at_250m\"", "\"entries\"",
                            "\"limb_dip_p95_deg\"", "\"tanh_fit\"", "\"strain_tip\"", "\"growth\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    // four entries: slip 0 (snapshot), 25, 50 (frames), 75 (the snapshot stands for frame 2)
    std::size_t entries = 0;
    for (std::size_t pos = json.find("\"file\":"); pos != std::string::npos; pos = json.find("\"file\":", pos + 1))
        ++entries;
    EXPECT_EQ(entries, 4u);
    EXPECT_EQ(json.find("frames/frame_0002.h5"), std::string::npos);
    // the breach criterion: half a coarse layer (55 m x 4 / 2) and two following entries
    const auto m = nlohmann::json::parse(json);
    EXPECT_DOUBLE_EQ(m["summary"]["breach_criterion"]["min_offset_m"].get<double>(), 110.0);
    EXPECT_EQ(m["summary"]["breach_criterion"]["persist_entries"], 2);
    EXPECT_DOUBLE_EQ(m["summary"]["breach_criterion"]["torn_depth_m"].get<double>(), 200.0);
    EXPECT_FALSE(m["entries"][0]["breached"].get<bool>());
}

TEST(Metrics, AnalyseBreachNeedsTheCoverTornThroughItsTop)
{
    // synthetic runs on the real scene's geometry (coarse: half a layer = 110 m), seven layers of 150 m
    // (the top one 100 m), bonded along their rows; frames every 25 m; from the 4th frame on, either a
    // crack: the top layer alone torn along the fault's up-dip projection and its hanging-wall part dropped
    // by 200 m, the layer below intact; or a cut: everything right of the projection dropped by 250 m,
    // more than a layer is thick, and every layer's bonds across it broken
    const SceneSpec spec =
        read_scene(std::string(STRATADEM_SOURCE_DIR) + "/experiments/fault_fold/flexural_slip_weak_growth.toml");
    Provenance p;
    p.scene_name = "synthetic";
    for (const bool cut : {false, true}) {
        TempDir dir;
        const fs::path run = dir.path() / "run";
        fs::create_directories(run / "frames");
        write_file_atomically((run / "config.resolved.toml").string(), to_toml(spec));
        Frame f = layered_pack(6000, 1000, 20, 150);
        bond_rows(f);
        for (int k = 0; k < 8; ++k) {
            Frame g = f;
            g.slip = 25.0 * k;
            if (k >= 3) {
                break_bonds_along(g, 3125, 70, cut ? -1 : 6);  // the bonds the step tears
                for (std::size_t i = 0; i < g.x.size(); ++i) {
                    if (g.x[i] <= 3125 - g.y[i] / std::tan(70 * kPi / 180)) continue;
                    if (cut)
                        g.y[i] -= 250;
                    else if (g.layer[i] == 6)
                        g.y[i] -= 200;
                }
            }
            write_snapshot((run / ("frames/frame_000" + std::to_string(k) + ".h5")).string(), g, p);
        }
        AnalyseOptions o;
        o.run_dir = run.string();
        ::testing::internal::CaptureStdout();
        ASSERT_EQ(analyse_run_directory(o), ExitStatus::done);
        ::testing::internal::GetCapturedStdout();
        std::ifstream in(run / "metrics.json");
        const auto m = nlohmann::json::parse(in);
        const auto& c = m["summary"]["breach_criterion"];
        EXPECT_DOUBLE_EQ(c["torn_top_slip_m"].get<double>(), 75.0);  // the top layer is torn either way
        EXPECT_TRUE(m["summary"]["bond_band_available"].get<bool>());
        EXPECT_EQ(m["summary"]["bond_band_height_vs_slip"].size(), cut ? 5u : 0u);  // entries with a band
        std::set<double> top_rows;  // bonded along rows only: each row of the top layer is a block
        for (std::size_t i = 0; i < f.y.size(); ++i)
            if (f.layer[i] == m["entries"][0]["top_pregrowth_layer"].get<int>()) top_rows.insert(f.y[i]);
        EXPECT_GE(top_rows.size(), 2u);
        EXPECT_EQ(m["summary"]["top_pregrowth_bonded_blocks_at_start"].get<std::size_t>(), top_rows.size());
        if (cut) {
            EXPECT_DOUBLE_EQ(m["summary"]["breach_slip_m"].get<double>(), 75.0);
            EXPECT_DOUBLE_EQ(m["summary"]["bond_band_breach_slip_m"].get<double>(), 75.0);  // the cross-check agrees
            EXPECT_EQ(m["entries"][3]["horizons"][0]["broken_bonds_in_band"], 4);  // one bond in each of 4 rows
        } else {
            EXPECT_TRUE(m["summary"]["breach_slip_m"].is_null());            // a crack over an intact layer
            EXPECT_TRUE(m["summary"]["bond_band_breach_slip_m"].is_null());  // nothing broke below it
            o.breach_torn_depth_m = 0;                                       // without the depth: a "breach"
            ::testing::internal::CaptureStdout();
            ASSERT_EQ(analyse_run_directory(o), ExitStatus::done);
            ::testing::internal::GetCapturedStdout();
            std::ifstream again(run / "metrics.json");
            EXPECT_DOUBLE_EQ(nlohmann::json::parse(again)["summary"]["breach_slip_m"].get<double>(), 75.0);
        }
    }
}
