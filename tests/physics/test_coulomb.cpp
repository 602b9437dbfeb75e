// Test 3: the Coulomb limit of the tangential spring (eq. 2), in both cohesion modes.
//
// Set-up: a free disc A (1 kg) is squeezed between a fixed frictionless vertical wall on its left
// and a kinematic disc B on its right, at the horizontal equilibrium overlap, so the A-B contact
// carries a constant normal load N (horizontal). Gravity along -y is then a purely tangential
// applied shear S = m g on that contact: A hangs on B by friction. A sticks when S is below the
// threshold (C0 + mu N with cohesion in the cap, mu N as printed) and slides down above it.
// On every step |Fs| <= cap for the current fn.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

constexpr double kKn = 1.0e4, kKs = 1.0e4, kMu = 0.5, kC0 = 2.0;
constexpr double kRadius = 1.0;
constexpr double kOverlap = 1.0e-3;  // A-B and A-wall overlaps: N = kn * overlap = 10 N
constexpr double kN = kKn * kOverlap;
constexpr double kAlpha = 140.0;  // ~0.7 of critical for the tangential mode (omega = 100)
constexpr double kDt = 5.0e-4;
constexpr int kStickSteps = 2000;  // 1 s: transients decay as exp(-70 t)
constexpr int kSlideSteps = 600;   // 0.3 s: the contact normal has turned by only ~2e-3 rad

struct Outcome {
    double max_excess = -1e300;  //!< max over steps of |Fs| - cap(fn)
    double fs_end = 0, fn_end = 0, history_end = 0;
    double drop = 0;  //!< downward displacement of A at the end, m
    double vy_end = 0;
    bool always_listed = true;
    int steps_at_cap = 0, steps = 0;
    double max_history_error = 0;  //!< max over sliding steps of ||history| - expected spring part|
};

Outcome shear(double applied, bool cohesion_in_cap, int nsteps)
{
    const double density = 1.0 / (M_PI * kRadius * kRadius);  // m = 1 kg
    const double xa = kRadius - kOverlap;                     // wall at x = 0
    const double xb = xa + 2 * kRadius - kOverlap;
    HostState h = make_particles({{xa, 0.0, kRadius}, {xb, 0.0, kRadius}}, {density});
    h.body(1) = 0;
    EngineParams p = quiet_params(kDt);
    p.gy = -applied / 1.0;
    p.damping = kAlpha;
    p.cohesion_in_cap = cohesion_in_cap;
    WallSegment wall;
    wall.ax = 0;
    wall.ay = -50;
    wall.bx = 0;
    wall.by = 50;
    wall.kn = kKn;
    Engine e(p, h, one_rule(kKn, kKs, kMu, kC0), 1, {wall}, {Body{}});
    Outcome o;
    for (int s = 0; s < nsteps; ++s) {
        e.step();
        bool found = false;
        const PairView pv = pair_between(e, 0, 1, found);
        if (!found) {
            o.always_listed = false;
            break;
        }
        const double cap = cohesion_in_cap ? kC0 + kMu * std::max(pv.fn, 0.0) : kMu * std::max(pv.fn, 0.0);
        const double excess = std::fabs(pv.fs) - cap;
        o.max_excess = std::max(o.max_excess, excess);
        if (std::fabs(excess) < 1e-9 * cap) {
            ++o.steps_at_cap;
            // sliding: the stored spring part is the cap (cohesion in the cap) or, as printed,
            // reset to mu fn - C0 so that spring + C0 sign = the cap
            const double spring = cohesion_in_cap ? cap : std::max(cap - kC0, 0.0);
            o.max_history_error = std::max(o.max_history_error, std::fabs(std::fabs(pv.history) - spring));
        }
        ++o.steps;
        o.fs_end = pv.fs;
        o.fn_end = pv.fn;
        o.history_end = pv.history;
    }
    const ById b = by_id(e);
    o.drop = -b.y[0];
    o.vy_end = b.vy[0];
    return o;
}

}  // namespace

TEST(Coulomb, CohesionInCapSticksBelowThreshold)
{
    const double threshold = kC0 + kMu * kN;  // 7 N
    const double S = 0.9 * threshold;         // above mu N: only the cohesion holds it
    ASSERT_GT(S, kMu * kN);
    const Outcome o = shear(S, true, kStickSteps);
    ASSERT_TRUE(o.always_listed);
    EXPECT_LE(o.max_excess, 1e-9 * threshold) << "|Fs| exceeded C0 + mu fn";
    EXPECT_NEAR(o.fn_end, kN, 1e-3 * kN);
    // static friction balances the load (up to the ~5e-4 tilt of the normal by the deflection)
    EXPECT_NEAR(std::fabs(o.fs_end), S, 1e-3 * S) << "static friction must balance the load";
    EXPECT_NEAR(std::fabs(o.history_end), S, 1e-3 * S);
    EXPECT_LT(std::fabs(o.vy_end), 1e-9);
    EXPECT_NEAR(o.drop, S / kKs, 0.02 * S / kKs) << "stuck disc: spring deflection S / ks";
}

TEST(Coulomb, CohesionInCapSlidesAboveThreshold)
{
    const double threshold = kC0 + kMu * kN;
    const double S = 1.3 * threshold;
    const Outcome o = shear(S, true, kSlideSteps);
    ASSERT_TRUE(o.always_listed);
    EXPECT_LE(o.max_excess, 1e-9 * threshold) << "|Fs| exceeded C0 + mu fn";
    EXPECT_GT(o.steps_at_cap, o.steps / 2) << "a sliding contact sits at the cap";
    EXPECT_LT(o.max_history_error, 1e-9 * threshold);
    // steady sliding against drag: m alpha v = S - (C0 + mu N)
    const double v_slide = (S - threshold) / (1.0 * kAlpha);
    EXPECT_NEAR(-o.vy_end, v_slide, 0.05 * v_slide);
    EXPECT_GT(o.drop, 4 * S / kKs) << "the disc must slide, not stick";
}

TEST(Coulomb, PrintedModeCapsAtMuN)
{
    // as printed (eq. 2): Fs = ks Xs + C0 sign(Xs), |Fs| <= mu fn, so the threshold is mu N (5 N)
    const double threshold = kMu * kN;
    {
        const double S = 0.9 * threshold;  // 4.5 N > C0
        ASSERT_GT(S, kC0);
        const Outcome o = shear(S, false, kStickSteps);
        ASSERT_TRUE(o.always_listed);
        EXPECT_LE(o.max_excess, 1e-9 * threshold) << "|Fs| exceeded mu fn";
        EXPECT_NEAR(std::fabs(o.fs_end), S, 1e-3 * S);
        EXPECT_NEAR(std::fabs(o.history_end), S - kC0, 1e-3 * S) << "spring part = Fs - C0";
        EXPECT_LT(std::fabs(o.vy_end), 1e-9);
        EXPECT_NEAR(o.drop, (S - kC0) / kKs, 0.02 * (S - kC0) / kKs);
    }
    {
        const double S = 1.3 * threshold;  // 6.5 N: would stick with cohesion in the cap (7 N)
        ASSERT_LT(S, kC0 + kMu * kN);
        const Outcome o = shear(S, false, kSlideSteps);
        ASSERT_TRUE(o.always_listed);
        EXPECT_LE(o.max_excess, 1e-9 * threshold) << "|Fs| exceeded mu fn";
        EXPECT_GT(o.steps_at_cap, o.steps / 2);
        EXPECT_LT(o.max_history_error, 1e-9 * threshold) << "spring part after sliding must be mu fn - C0";
        const double v_slide = (S - threshold) / (1.0 * kAlpha);
        EXPECT_NEAR(-o.vy_end, v_slide, 0.05 * v_slide);
        EXPECT_GT(o.drop, 4 * S / kKs);
        const Outcome with_cap = shear(S, true, kStickSteps);
        EXPECT_LT(std::fabs(with_cap.vy_end), 1e-9) << "the same load sticks with cohesion in the cap";
    }
}
