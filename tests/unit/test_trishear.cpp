// Trishear (repro/trishear.*, docs/trishear.md): the velocity field against Zehnder & Allmendinger's
// symmetric formulas, its continuity at the zone edges and its divergence; forward then backward returns
// the points; the linear field keeps a polygon's area; synthetic folds (made by forward with known
// parameters) invert back to their P/S and apical angle, clean and with one element radius of noise;
// unfolded horizons invert to zero slip; the horizon CSV reader and the Horizon converter.
#include "repro/trishear.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace stratadem;

namespace {

constexpr double kPi = 3.14159265358979323846;

double rad(double deg)
{
    return deg * kPi / 180.0;
}

TrishearParams make_params(double dip, double apical, double hw_fraction, double ps, double slip, double s, bool normal)
{
    TrishearParams p;
    p.tip_x = 0;
    p.tip_y = 0;
    p.dip_deg = dip;
    p.apical_deg = apical;
    p.hw_fraction = hw_fraction;
    p.ps = ps;
    p.slip = slip;
    p.exponent = s;
    p.normal = normal;
    return p;
}

double polygon_area(const TrishearPoints& poly)
{
    double a = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d& p = poly[i];
        const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
        a += p.x() * q.y() - q.x() * p.y();
    }
    return 0.5 * a;
}

double max_distance(const TrishearPoints& a, const TrishearPoints& b)
{
    double e = 0;
    for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).norm());
    return e;
}

// The field's parameter sets: symmetric and asymmetric, linear and with exponents, both senses.
struct FieldCase {
    double hw_fraction, s;
    bool normal;
};
const std::vector<FieldCase> kFieldCases{{0.5, 1, true},  {0.5, 2, true},    {0.3, 1, true},   {0.7, 2, false},
                                         {0.5, 1, false}, {0.35, 3.5, true}, {0.6, 1.5, false}};

}  // namespace

// ---- the velocity field ------------------------------------------------------------------------------

TEST(TrishearField, MatchesZehnderAllmendingerSymmetricFormulas)
{
    for (const double s : {1.0, 2.0, 3.0}) {
        for (const bool normal : {true, false}) {
            const TrishearParams p = make_params(70, 60, 0.5, 2, 100, s, normal);
            const double m = std::tan(rad(30)), v0 = normal ? -1.0 : 1.0;
            for (const double x : {5.0, 200.0, 1500.0}) {
                for (const double f : {-0.95, -0.5, -0.1, 0.05, 0.3, 0.8, 0.99}) {
                    const double y = f * m * x;
                    const Eigen::Vector2d v = trishear_velocity(p, x, y);
                    const double r = y / (m * x);
                    double vx, vy;
                    if (s == 1.0) {  // Z&A 2000 eq. 6
                        vx = 0.5 * v0 * (r + 1);
                        vy = 0.25 * v0 * m * (r * r - 1);
                    } else {  // concentration factor c = s (SCIENCE.md §7)
                        const double sg = r > 0 ? 1.0 : -1.0;
                        vx = 0.5 * v0 * (sg * std::pow(std::abs(r), 1 / s) + 1);
                        vy = 0.5 * v0 * m / (1 + s) * (std::pow(std::abs(r), (1 + s) / s) - 1);
                    }
                    EXPECT_NEAR(v.x(), vx, 1e-14) << "s " << s << " x " << x << " y " << y;
                    EXPECT_NEAR(v.y(), vy, 1e-14) << "s " << s << " x " << x << " y " << y;
                }
            }
        }
    }
}

TEST(TrishearField, ContinuousAtBothZoneEdgesAndRigidOutside)
{
    for (const FieldCase& c : kFieldCases) {
        const TrishearParams p = make_params(70, 70, c.hw_fraction, 2, 100, c.s, c.normal);
        const double v0 = c.normal ? -1.0 : 1.0;
        const double psi_hw = rad(70 * c.hw_fraction), psi_fw = rad(70 * (1 - c.hw_fraction));
        for (const double r : {3.0, 250.0, 4000.0}) {
            // At angle a from the fault line (positive towards the hanging wall), radius r from the tip.
            const auto at = [&](double a) { return trishear_velocity(p, r * std::cos(a), r * std::sin(a)); };
            double previous_hw = 1, previous_fw = 1;
            for (const double eps : {1e-2, 1e-4, 1e-6, 1e-9}) {
                const double jump_hw = (at(psi_hw + eps) - at(psi_hw - eps)).norm();
                const double jump_fw = (at(-psi_fw - eps) - at(-psi_fw + eps)).norm();
                // Lipschitz: the jump shrinks linearly with the angular distance
                EXPECT_LT(jump_hw, 5 * eps) << "hw " << c.hw_fraction << " s " << c.s << " r " << r << " eps " << eps;
                EXPECT_LT(jump_fw, 5 * eps) << "hw " << c.hw_fraction << " s " << c.s << " r " << r << " eps " << eps;
                EXPECT_LE(jump_hw, previous_hw);
                EXPECT_LE(jump_fw, previous_fw);
                previous_hw = jump_hw;
                previous_fw = jump_fw;
            }
            // the limits are the rigid velocities
            EXPECT_NEAR((at(psi_hw - 1e-9) - Eigen::Vector2d(v0, 0)).norm(), 0, 1e-8);
            EXPECT_NEAR(at(-psi_fw + 1e-9).norm(), 0, 1e-8);
            // continuous across the fault line ahead of the tip (v_x = v0 β there)
            const double beta = std::tan(psi_hw) / (std::tan(psi_hw) + std::tan(psi_fw));
            EXPECT_NEAR((at(1e-40) - at(-1e-40)).norm(), 0, 1e-9);
            EXPECT_NEAR(at(0).x(), v0 * beta, 1e-14);
            // rigid outside the zone
            for (const double a : {psi_hw + 0.01, 1.5, 2.5, 3.1}) EXPECT_EQ(at(a), Eigen::Vector2d(v0, 0)) << a;
            for (const double a : {-psi_fw - 0.01, -1.5, -2.5, -3.1}) EXPECT_EQ(at(a), Eigen::Vector2d(0, 0)) << a;
        }
        // behind the tip: hanging wall (y >= 0) rigid, footwall fixed
        for (const double x : {-1e-6, -10.0, -3000.0}) {
            EXPECT_EQ(trishear_velocity(p, x, 1e-9), Eigen::Vector2d(v0, 0));
            EXPECT_EQ(trishear_velocity(p, x, 500.0), Eigen::Vector2d(v0, 0));
            EXPECT_EQ(trishear_velocity(p, x, -1e-9), Eigen::Vector2d(0, 0));
            EXPECT_EQ(trishear_velocity(p, x, -500.0), Eigen::Vector2d(0, 0));
        }
    }
}

TEST(TrishearField, DivergenceFreeInsideTheZone)
{
    for (const FieldCase& c : kFieldCases) {
        const TrishearParams p = make_params(70, 80, c.hw_fraction, 2, 100, c.s, c.normal);
        const double psi_hw = rad(80 * c.hw_fraction), psi_fw = rad(80 * (1 - c.hw_fraction));
        for (const double r : {20.0, 700.0}) {
            for (const double f : {-0.9, -0.6, -0.2, 0.2, 0.5, 0.9}) {
                const double a = f > 0 ? f * psi_hw : f * psi_fw;
                const double x = r * std::cos(a), y = r * std::sin(a), h = 1e-4 * r;
                const double div = (trishear_velocity(p, x + h, y).x() - trishear_velocity(p, x - h, y).x()) / (2 * h) +
                                   (trishear_velocity(p, x, y + h).y() - trishear_velocity(p, x, y - h).y()) / (2 * h);
                EXPECT_NEAR(div * r, 0, 1e-6) << "hw " << c.hw_fraction << " s " << c.s << " at " << x << ", " << y;
            }
        }
    }
}

TEST(TrishearField, RejectsInvalidParametersNamingThem)
{
    const auto message = [](TrishearParams p) {
        try {
            validate_trishear(p);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const TrishearParams ok = make_params(70, 60, 0.5, 2, 100, 1, true);
    EXPECT_EQ(message(ok), "");
    TrishearParams p = ok;
    p.apical_deg = 190;
    EXPECT_NE(message(p).find("apical_deg = 190"), std::string::npos) << message(p);
    p = ok;
    p.ps = -1;
    EXPECT_NE(message(p).find("ps = -1"), std::string::npos) << message(p);
    p = ok;
    p.exponent = 0.5;
    EXPECT_NE(message(p).find("exponent = 0.5"), std::string::npos) << message(p);
    p = ok;
    p.hw_fraction = 0.9;
    p.apical_deg = 120;  // ψ_hw = 108°
    EXPECT_NE(message(p).find("hw_fraction = 0.9"), std::string::npos) << message(p);
    p = ok;
    p.dip_deg = 0;
    EXPECT_NE(message(p).find("dip_deg = 0"), std::string::npos) << message(p);
    p = ok;
    p.slip = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(message(p).find("slip = nan"), std::string::npos) << message(p);
    TrishearPoints pts{{0, 0}};
    EXPECT_THROW(trishear_forward(ok, pts, 0.0), std::invalid_argument);
    EXPECT_THROW(trishear_forward(ok, pts, 1.0, -1.0), std::invalid_argument);
}

// ---- forward and backward ------------------------------------------------------------------------------

TEST(TrishearKinematics, FinalTipAndRigidBlocks)
{
    for (const bool normal : {true, false}) {
        const TrishearParams p = make_params(70, 60, 0.5, 2.5, 300, 1, normal);
        const Eigen::Vector2d tip = trishear_final_tip(p);
        EXPECT_NEAR(tip.x(), -750 * std::cos(rad(70)), 1e-9);
        EXPECT_NEAR(tip.y(), 750 * std::sin(rad(70)), 1e-9);
        // deep below the tip: the hanging wall moves rigidly by the slip along the fault, the footwall not
        TrishearPoints pts{{500, -1000}, {-500, -1000}};
        trishear_forward(p, pts, 10.0);
        const Eigen::Vector2d d = (normal ? 300.0 : -300.0) * Eigen::Vector2d(std::cos(rad(70)), -std::sin(rad(70)));
        EXPECT_NEAR((pts[0] - Eigen::Vector2d(500, -1000) - d).norm(), 0, 1e-9);
        EXPECT_NEAR((pts[1] - Eigen::Vector2d(-500, -1000)).norm(), 0, 1e-9);
    }
}

TEST(TrishearKinematics, ForwardThenBackwardReturnsThePoints)
{
    struct Case {
        double dip, apical, hw_fraction, ps, s;
        bool normal;
    };
    const std::vector<Case> cases{{70, 60, 0.5, 2.5, 1, true},   {30, 80, 0.5, 1.5, 1, false},
                                  {70, 60, 0.5, 2.5, 2, true},   {30, 60, 0.5, 0.5, 2, false},
                                  {70, 60, 0.3, 3.0, 1, true},   {70, 70, 0.7, 3.0, 2, true},
                                  {30, 50, 0.35, 1.0, 2, false}, {70, 90, 0.6, 0.0, 1, true}};
    for (const Case& c : cases) {
        const TrishearParams p = make_params(c.dip, c.apical, c.hw_fraction, c.ps, 300, c.s, c.normal);
        TrishearPoints initial;
        for (double z = 100; z <= 2500; z += 400)
            for (double x = -2500; x <= 2500; x += 20) initial.emplace_back(x, z);
        TrishearPoints pts = initial;
        trishear_forward(p, pts, 5.0, 1e-9);
        const double moved = max_distance(pts, initial);
        EXPECT_GT(moved, 299.0);
        trishear_backward(p, pts, 5.0, 1e-9);
        const double err = max_distance(pts, initial);
        EXPECT_LT(err, 1e-6) << "dip " << c.dip << " psi " << c.apical << " hw " << c.hw_fraction << " P/S " << c.ps
                             << " s " << c.s;
        std::printf("[ trishear ] round trip dip %g psi %g hw %g P/S %g s %g %s: max error %.2e m\n", c.dip, c.apical,
                    c.hw_fraction, c.ps, c.s, c.normal ? "normal" : "reverse", err);
    }
}

TEST(TrishearKinematics, FixedStepConvergesAtLeastThirdOrder)
{
    // One RK4 step per increment, no subdivision: the error against a tight adaptive reference falls by
    // more than 2^3 when the step halves (zone entries and exits are handled exactly, the field is smooth
    // inside the linear symmetric zone).
    const TrishearParams p = make_params(70, 60, 0.5, 2.5, 300, 1, true);
    TrishearPoints initial;
    for (double z = 900; z <= 2500; z += 400)
        for (double x = -2500; x <= 2500; x += 20) initial.emplace_back(x, z);  // all above the final tip
    TrishearPoints ref = initial;
    trishear_forward(p, ref, 1.0, 1e-11);
    std::vector<double> errors;
    for (const double h : {20.0, 10.0, 5.0}) {
        TrishearPoints pts = initial;
        trishear_forward(p, pts, h);
        errors.push_back(max_distance(pts, ref));
    }
    std::printf("[ trishear ] fixed-step forward error, step 20/10/5 m: %.2e %.2e %.2e m\n", errors[0], errors[1],
                errors[2]);
    EXPECT_GT(errors[0] / errors[1], 8.0);
    EXPECT_GT(errors[1] / errors[2], 8.0);
    EXPECT_LT(errors[2], 1e-3);
}

TEST(TrishearKinematics, LinearFieldPreservesArea)
{
    // A 600 m square straddling both zone boundaries, ahead of the final tip, 1000 vertices per edge.
    for (const double hw : {0.5, 0.3}) {
        for (const double s : {1.0, 2.0}) {
            const TrishearParams p = make_params(70, 40, hw, 2, 200, s, true);
            const double cx = -1000 / std::tan(rad(70)), cz = 1000, half = 300;
            TrishearPoints poly;
            const int n = 1000;
            for (int k = 0; k < n; ++k) poly.emplace_back(cx - half + 2 * half * k / n, cz - half);
            for (int k = 0; k < n; ++k) poly.emplace_back(cx + half, cz - half + 2 * half * k / n);
            for (int k = 0; k < n; ++k) poly.emplace_back(cx + half - 2 * half * k / n, cz + half);
            for (int k = 0; k < n; ++k) poly.emplace_back(cx - half, cz + half - 2 * half * k / n);
            const double a0 = polygon_area(poly);
            const TrishearPoints before = poly;
            trishear_forward(p, poly, 2.0, 1e-9);
            ASSERT_LT(trishear_final_tip(p).y(), cz - half);
            // the square was deformed (by the zone), not only moved
            double strain = 0;
            for (std::size_t i = 0; i < poly.size(); ++i) strain = std::max(strain, (poly[i] - before[i]).norm());
            EXPECT_GT(strain, 50.0);
            const double rel = std::abs(polygon_area(poly) / a0 - 1);
            std::printf("[ trishear ] area change hw %g s %g: %.2e (relative)\n", hw, s, rel);
            EXPECT_LT(rel, 1e-6) << "hw " << hw << " s " << s;  // s = 2 is divergence-free too
        }
    }
}

// ---- inversion -------------------------------------------------------------------------------------------

namespace {

// A synthetic growth-free fold: four horizontal horizons (z = 600 ... 2400 m) over x in [−3000, 3000] m at
// 12 m spacing (bins of 2 R̄ at paper resolution), folded by a normal fault dipping 70° from the tip (0, 0).
std::vector<TrishearPoints> synthetic_fold(const TrishearParams& p, double noise, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<TrishearPoints> horizons;
    for (const double z : {600.0, 1200.0, 1800.0, 2400.0}) {
        TrishearPoints h;
        for (double x = -3000; x <= 3000; x += 12) h.emplace_back(x, z);
        trishear_forward(p, h, 1.0, 1e-9);
        if (noise > 0)
            for (Eigen::Vector2d& q : h) q.y() += noise * gauss(rng);
        horizons.push_back(std::move(h));
    }
    return horizons;
}

// The test grid: as the defaults in kind, coarser, and with no node on the true values.
TrishearInversionOptions test_options(const TrishearParams& truth, std::size_t points_per_horizon)
{
    const Eigen::Vector2d tip = trishear_final_tip(truth);
    TrishearInversionOptions o;
    o.tip_x = TrishearAxis::range(tip.x() - 230, tip.x() + 170, 3);
    o.tip_y = TrishearAxis::range(tip.y() - 330, tip.y() + 270, 3);
    o.apical_deg = TrishearAxis::range(25, 115, 10);  // 10° steps
    o.ps = TrishearAxis::range(0.25, 5.75, 12);       // 0.5 steps
    o.slip = TrishearAxis::range(0.83 * truth.slip, 1.23 * truth.slip, 3);
    o.max_points_per_horizon = points_per_horizon;
    return o;
}

struct FoldCase {
    double ps, apical;
};

class TrishearInversionClean : public ::testing::TestWithParam<FoldCase> {};
class TrishearInversionNoisy : public ::testing::TestWithParam<FoldCase> {};

std::string fold_name(const ::testing::TestParamInfo<FoldCase>& info)
{
    char b[64];
    std::snprintf(b, sizeof b, "ps%02d_psi%d", static_cast<int>(std::lround(info.param.ps * 10)),
                  static_cast<int>(info.param.apical));
    return b;
}

}  // namespace

TEST_P(TrishearInversionClean, RecoversPsAndApicalAngle)
{
    const FoldCase c = GetParam();
    const TrishearParams truth = make_params(70, c.apical, 0.5, c.ps, 300, 1, true);
    const std::vector<TrishearPoints> horizons = synthetic_fold(truth, 0.0, 1);
    const auto t0 = std::chrono::steady_clock::now();
    const TrishearInversionResult r = invert_trishear(horizons, test_options(truth, 100));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ trishear ] clean P/S %g psi %g: P/S %.4f (%+.2f %%) psi %.3f slip %.2f tip (%.1f, %.1f) "
                "misfit %.4f m, %zu evaluations, %.2f s\n",
                c.ps, c.apical, r.best.ps, 100 * (r.best.ps / c.ps - 1), r.best.apical_deg, r.best.slip,
                r.best_final_tip.x(), r.best_final_tip.y(), r.misfit, r.evaluations, seconds);
    EXPECT_NEAR(r.best.ps, c.ps, 0.05 * c.ps);
    EXPECT_NEAR(r.best.apical_deg, c.apical, 2.0);
    EXPECT_NEAR(r.best.slip, truth.slip, 0.02 * truth.slip);
    EXPECT_LT(r.misfit, 0.5);
    EXPECT_NEAR((r.best_final_tip - trishear_final_tip(truth)).norm(), 0, 20.0);
    // the reported model is the one evaluated: its misfit and its final tip agree
    EXPECT_NEAR(trishear_restoration_misfit(r.best, horizons, 10.0), r.misfit, 0.05);
    EXPECT_EQ(r.grid_evaluations, 3u * 3u * 10u * 12u * 3u);
    EXPECT_GT(r.evaluations, r.grid_evaluations);
    EXPECT_LE(r.ps.min, r.best.ps);
    EXPECT_GE(r.ps.max, r.best.ps);
}

INSTANTIATE_TEST_SUITE_P(Trishear, TrishearInversionClean,
                         ::testing::Values(FoldCase{1.5, 40}, FoldCase{1.5, 60}, FoldCase{1.5, 90}, FoldCase{2.5, 40},
                                           FoldCase{2.5, 60}, FoldCase{2.5, 90}, FoldCase{4, 40}, FoldCase{4, 60},
                                           FoldCase{4, 90}),
                         fold_name);

TEST_P(TrishearInversionNoisy, RecoversPsAndApicalAngleWithinHonestTolerances)
{
    // Gaussian noise of one element radius (6 m at paper resolution) on every height, all 501 points of each
    // horizon used. The misfit floor is then the noise itself and many models restore the horizons about as
    // well as the true one: the apical angle stays within 2°, but P/S is weakly constrained (the reported
    // spread covers most of the grid's P/S range). The search itself must succeed: the best misfit is no
    // worse than the true model's. Measured (docs/trishear.md): P/S off by +28 % (1.5/40°, the worst case:
    // the models near P/S 1.9 restore these noisy points *better* than the truth), +1.5 % (2.5/60°),
    // +0.7 % (4/90°); other seeds at 1.5/40° gave −8 % to +0 %. Asserted: P/S within 30 %, apical within 2°,
    // the truth inside the spread.
    const FoldCase c = GetParam();
    const TrishearParams truth = make_params(70, c.apical, 0.5, c.ps, 300, 1, true);
    const std::vector<TrishearPoints> horizons = synthetic_fold(truth, 6.0, 20240917);
    const auto t0 = std::chrono::steady_clock::now();
    TrishearInversionOptions o = test_options(truth, 0);
    o.spread_abs = 0.5;  // m: acceptable within 10 % + 0.5 m of the best misfit
    const TrishearInversionResult r = invert_trishear(horizons, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ trishear ] noisy P/S %g psi %g: P/S %.4f (%+.2f %%) psi %.3f slip %.2f misfit %.3f m "
                "(true model %.3f), spread P/S %.2f..%.2f psi %.1f..%.1f, %zu evaluations, %.2f s\n",
                c.ps, c.apical, r.best.ps, 100 * (r.best.ps / c.ps - 1), r.best.apical_deg, r.best.slip, r.misfit,
                trishear_restoration_misfit(truth, horizons, 10.0), r.ps.min, r.ps.max, r.apical_deg.min,
                r.apical_deg.max, r.evaluations, seconds);
    EXPECT_NEAR(r.best.ps, c.ps, 0.30 * c.ps);
    EXPECT_LE(r.misfit, trishear_restoration_misfit(truth, horizons, o.step_m) + 0.02);
    EXPECT_NEAR(r.best.apical_deg, c.apical, 2.0);
    EXPECT_GT(r.misfit, 4.0);  // the noise cannot be restored away
    EXPECT_LT(r.misfit, 7.0);
    EXPECT_LE(r.ps.min, c.ps);
    EXPECT_GE(r.ps.max, c.ps);
    EXPECT_LE(r.apical_deg.min, c.apical);
    EXPECT_GE(r.apical_deg.max, c.apical);
}

INSTANTIATE_TEST_SUITE_P(Trishear, TrishearInversionNoisy,
                         ::testing::Values(FoldCase{1.5, 40}, FoldCase{2.5, 60}, FoldCase{4, 90}), fold_name);

TEST(TrishearInversion, UnfoldedHorizonsInvertToZeroSlip)
{
    // Straight lines (two horizontal, one tilted) across the fault: any slip offsets them, slip 0 restores
    // them exactly.
    std::vector<TrishearPoints> horizons(3);
    for (double x = -3000; x <= 3000; x += 24) {
        horizons[0].emplace_back(x, 800);
        horizons[1].emplace_back(x, 1600);
        horizons[2].emplace_back(x, 2200 + 0.05 * x);
    }
    TrishearInversionOptions o;
    o.tip_x = TrishearAxis::range(-600, 0, 3);
    o.tip_y = TrishearAxis::range(300, 1500, 3);
    o.slip = TrishearAxis::range(0, 400, 3);
    o.apical_deg = TrishearAxis::range(20, 120, 6);
    o.ps = TrishearAxis::range(0, 6, 7);
    const TrishearInversionResult r = invert_trishear(horizons, o);
    std::printf("[ trishear ] unfolded: slip %.3g m, misfit %.3g m, spread slip %.3g..%.3g m\n", r.best.slip, r.misfit,
                r.slip.min, r.slip.max);
    EXPECT_LT(r.best.slip, 1e-6);
    EXPECT_LT(r.misfit, 1e-6);
    EXPECT_LT(r.slip.max, 1.0);
    // any slip is worse
    TrishearParams some = r.best;
    some.slip = 50;
    EXPECT_GT(trishear_restoration_misfit(some, horizons, 10.0), 1.0);
}

TEST(TrishearInversion, FreeDipIsRecoveredToo)
{
    const TrishearParams truth = make_params(67, 55, 0.5, 2.2, 300, 1, true);
    const std::vector<TrishearPoints> horizons = synthetic_fold(truth, 0.0, 1);
    TrishearInversionOptions o = test_options(truth, 80);
    o.dip_deg = TrishearAxis::range(60, 80, 3);
    o.slip = TrishearAxis::fixed(300);
    const TrishearInversionResult r = invert_trishear(horizons, o);
    std::printf("[ trishear ] free dip: dip %.2f P/S %.3f psi %.2f misfit %.4f m, %zu evaluations\n", r.best.dip_deg,
                r.best.ps, r.best.apical_deg, r.misfit, r.evaluations);
    EXPECT_NEAR(r.best.dip_deg, 67, 1.0);
    EXPECT_NEAR(r.best.ps, 2.2, 0.05 * 2.2);
    EXPECT_NEAR(r.best.apical_deg, 55, 2.0);
}

TEST(TrishearInversion, IsDeterministicAndChecksItsOptions)
{
    const TrishearParams truth = make_params(70, 60, 0.5, 2.5, 300, 1, true);
    const std::vector<TrishearPoints> horizons = synthetic_fold(truth, 6.0, 7);
    TrishearInversionOptions o = test_options(truth, 40);
    o.apical_deg.nodes = 4;
    o.ps.nodes = 4;
    o.starts = 2;
    o.max_evals = 150;
    const TrishearInversionResult a = invert_trishear(horizons, o), b = invert_trishear(horizons, o);
    EXPECT_EQ(a.misfit, b.misfit);
    EXPECT_EQ(a.best.ps, b.best.ps);
    EXPECT_EQ(a.best.tip_x, b.best.tip_x);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.starts.size(), 2u);

    TrishearInversionOptions unset;  // tip and slip axes not given
    EXPECT_THROW(invert_trishear(horizons, unset), std::invalid_argument);
    TrishearInversionOptions bad = o;
    bad.apical_deg = TrishearAxis::range(20, 200, 5);
    EXPECT_THROW(invert_trishear(horizons, bad), std::invalid_argument);
    bad = o;
    bad.ps = TrishearAxis::range(0, 6, 1);  // free but one node
    EXPECT_THROW(invert_trishear(horizons, bad), std::invalid_argument);
    EXPECT_THROW(invert_trishear({TrishearPoints{{0, 0}, {1, 1}}}, o), std::invalid_argument);
}

TEST(TrishearInversion, TlsLineResiduals)
{
    TrishearPoints line;
    for (int i = 0; i < 50; ++i) line.emplace_back(10.0 * i, 3.0 + 2.0 * i);  // steep, exactly straight
    EXPECT_NEAR(tls_line_sum_squares(line), 0, 1e-6);
    // pairs 1 m either side of a 45° line, perpendicular to it: the line is the fit, sum of squares = n
    TrishearPoints pairs;
    const double s = std::sqrt(0.5);
    for (int i = 0; i < 20; ++i) {
        pairs.emplace_back(i - s, i + s);
        pairs.emplace_back(i + s, i - s);
    }
    EXPECT_NEAR(tls_line_sum_squares(pairs), 40.0, 1e-9);
    EXPECT_EQ(tls_line_sum_squares(TrishearPoints{{0, 0}, {1, 5}}), 0.0);
}

// ---- horizons in ---------------------------------------------------------------------------------------

TEST(TrishearHorizonIO, ReadsCsvAndNamesFileAndLineInErrors)
{
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/trishear_good.csv";
    {
        std::ofstream f(good);
        f << "Horizon, x ,z\r\n# comment\n\nh1,0,100\nh2,-5.5,200\nh1,12,101.5\n  h2 , 7e1 , 2.1e2 \n";
    }
    const TrishearHorizonSet set = read_trishear_horizons_csv(good);
    ASSERT_EQ(set.names, (std::vector<std::string>{"h1", "h2"}));
    ASSERT_EQ(set.horizons.size(), 2u);
    ASSERT_EQ(set.horizons[0].size(), 2u);
    EXPECT_EQ(set.horizons[0][1], Eigen::Vector2d(12, 101.5));
    EXPECT_EQ(set.horizons[1][1], Eigen::Vector2d(70, 210));

    const auto error_of = [&](const std::string& name, const std::string& text) {
        const std::string path = dir + "/" + name;
        std::ofstream(path) << text;
        try {
            read_trishear_horizons_csv(path);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    std::string e = error_of("trishear_noheader.csv", "h1,0,1\n");
    EXPECT_NE(e.find("trishear_noheader.csv:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("header"), std::string::npos) << e;
    e = error_of("trishear_badnum.csv", "horizon,x,z\nh1,0,1\nh1,2,abc\n");
    EXPECT_NE(e.find("trishear_badnum.csv:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("'abc'"), std::string::npos) << e;
    e = error_of("trishear_fields.csv", "horizon,x,z\nh1,0\n");
    EXPECT_NE(e.find("trishear_fields.csv:2:"), std::string::npos) << e;
    e = error_of("trishear_label.csv", "horizon,x,z\n,0,1\n");
    EXPECT_NE(e.find("trishear_label.csv:2: empty horizon label"), std::string::npos) << e;
    e = error_of("trishear_empty.csv", "");
    EXPECT_NE(e.find("no header"), std::string::npos) << e;
    EXPECT_THROW(read_trishear_horizons_csv(dir + "/does_not_exist.csv"), std::runtime_error);
}

TEST(TrishearHorizonIO, HorizonToPointsDropsNaNBins)
{
    Horizon h;
    h.x = {0, 10, 20, 30};
    h.z = {1, metrics_nan, 3, 4};
    h.z_raw = {1.5, 2.5, metrics_nan, 4.5};
    const TrishearPoints p = horizon_points(h);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[1], Eigen::Vector2d(20, 3));
    const TrishearPoints r = horizon_points(h, true);
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[2], Eigen::Vector2d(30, 4.5));
}
