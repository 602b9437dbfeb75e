// Test 2: a bonded pair pulled apart at constant speed (eq. 1 with breakage), then pushed back.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace stratadem;
using namespace stratadem::testing;

// Disc 0 is kinematic (body 0) and pulled away from disc 1 at constant speed; disc 1 is free but
// heavy, so the pair separates at almost the body speed. Every step the listed pair force must be
// the eq. 1 value for the current distance: kn (R - r) while the bond is intact (r < r0), exactly
// zero from the step where r first reaches r0 = (1 + eps_b) R (the bond breaks there and the
// flag stays set), zero at any r >= R afterwards (no tension, also after the pair has left the list
// and come back), and kn (R - r) > 0 again once the discs are pushed back into contact.
TEST(BondedPair, PullApartBreaksAtR0ThenRepulsionOnly)
{
    const double kn = 1.0e4, eps_b = 0.01, radius = 1.0, R = 2 * radius, r0 = (1 + eps_b) * R;
    const double heavy_density = 1.0e6 / M_PI;  // disc 1: 1e6 kg (omega = 0.1 rad/s)
    HostState h = make_particles({{0.0, 0.0, radius}, {R, 0.0, radius}}, {heavy_density});
    h.body(0) = 0;
    const double speed = 0.1;  // m/s, pulling disc 0 to -x
    const double dt = 1.0e-3;  // r0 - R = 0.02 m is crossed in ~200 steps
    EngineParams p = quiet_params(dt);
    Engine e(p, h, one_rule(kn, 0, 0, 0, eps_b, 1), 1, {}, {Body{-speed, 0.0}});
    ASSERT_EQ(e.create_bonds(1e-6), 1);
    ASSERT_EQ(bond_state(e.bonds(), 0, 1), 0);

    const double ftol = 1e-9 * kn * R;  // rounding of kn (R - r)
    long break_step = -1;
    double r_prev = R;
    // phase 1: pull until the pair is far beyond the list cutoff
    for (int s = 0; s < 10000; ++s) {
        e.step();
        bool found = false;
        const PairView pv = pair_between(e, 0, 1, found);
        const ById b = by_id(e);
        const double r = std::hypot(b.x[1] - b.x[0], b.y[1] - b.y[0]);
        ASSERT_GE(r, r_prev) << "the pair must separate monotonically at step " << e.step_count();
        r_prev = r;
        const int state = bond_state(e.bonds(), 0, 1);
        if (break_step < 0) {
            // intact up to (not including) the step where r first reaches r0
            ASSERT_TRUE(found) << "an intact bond must stay listed, step " << e.step_count();
            ASSERT_NEAR(pv.r, r, 1e-12);
            if (r < r0) {
                ASSERT_EQ(state, 0) << "bond broke early at r = " << r << " < r0 = " << r0 << ", step "
                                    << e.step_count();
                ASSERT_GE(pair_bond_entry(e, pv.pair), 0)
                    << "an intact bond must be its pair's, step " << e.step_count();
                ASSERT_NEAR(pv.fn, kn * (R - r), ftol) << "bond force at step " << e.step_count() << ", r = " << r;
                if (r > R) {
                    ASSERT_LT(pv.fn, 0.0) << "bond must be in tension";
                }
            } else {
                ASSERT_EQ(state, 1) << "bond must break in the step r first reaches r0 (r = " << r << ")";
                ASSERT_EQ(pair_bond_entry(e, pv.pair), -1) << "the pair must drop its broken bond in that step";
                ASSERT_EQ(pv.fn, 0.0) << "no tension in the breaking step";
                ASSERT_EQ(pv.fs, 0.0);
                break_step = e.step_count();
            }
        } else {
            ASSERT_EQ(state, 1) << "a broken bond must stay broken, step " << e.step_count();
            if (found) {
                ASSERT_EQ(pair_bond_entry(e, pv.pair), -1) << "a listed pair must not list a broken bond";
                ASSERT_EQ(pv.fn, 0.0) << "tension after breaking at r = " << r;
            }
        }
        if (r > r0 + 3 * e.neighbours().skin) break;
    }
    ASSERT_GT(break_step, 0) << "the bond never broke";
    bool listed = true;
    pair_between(e, 0, 1, listed);
    ASSERT_FALSE(listed) << "the pair should have left the neighbour list";
    const double v1_after = by_id(e).vx[1];

    // phase 2: push disc 0 back into disc 1 (through the r0 > r > R band, where a reformed bond
    // would pull) and on to a small overlap
    e.set_body_velocity(0, speed, 0.0);
    bool touched = false;
    bool relisted = false;
    int contact_steps = 0;
    for (int s = 0; s < 10000; ++s) {
        e.step();
        bool found = false;
        const PairView pv = pair_between(e, 0, 1, found);
        const ById b = by_id(e);
        const double r = std::hypot(b.x[1] - b.x[0], b.y[1] - b.y[0]);
        ASSERT_EQ(bond_state(e.bonds(), 0, 1), 1) << "the bond reformed at step " << e.step_count();
        if (found) {
            relisted = true;
            if (r >= R) {
                ASSERT_EQ(pv.fn, 0.0) << "tension without a bond at r = " << r << ", step " << e.step_count();
            } else {
                touched = true;
                ++contact_steps;
                ASSERT_NEAR(pv.fn, kn * (R - r), ftol) << "repulsion at step " << e.step_count() << ", r = " << r;
                ASSERT_GT(pv.fn, 0.0);
            }
        } else {
            ASSERT_GT(r, R) << "a touching pair is missing from the list";
        }
        if (r < R - 0.005) break;
    }
    EXPECT_TRUE(relisted);
    EXPECT_TRUE(touched) << "the discs never came back into contact";
    EXPECT_GT(contact_steps, 10);
    // the heavy disc felt the pull before the break (moved to -x), and the push afterwards
    EXPECT_LT(v1_after, 0.0);
    EXPECT_GT(by_id(e).vx[1], v1_after);
}

// A light free disc dragged through a viscous medium (damping alpha) by a kinematic disc: the
// bond carries the steady drag alpha m v, i.e. stretches by alpha m v / kn, with kn (R - r) on every
// step; jerked away, the bond breaks in the step where r first reaches r0, not before.
TEST(BondedPair, LightFollowerFeelsBondForceUntilBreak)
{
    const double kn = 1.0e4, eps_b = 0.02, radius = 0.5, R = 2 * radius, r0 = (1 + eps_b) * R;
    const double density = 1.0 / (M_PI * radius * radius);  // 1 kg
    HostState h = make_particles({{0.0, 0.0, radius}, {R, 0.0, radius}}, {density});
    h.body(1) = 0;
    const double dt = 1.0e-3;
    EngineParams p = quiet_params(dt);
    p.damping = 50.0;  // the follower is dragged: steady stretch alpha m v / kn = 2.5e-4 m at v = 0.05
    Engine e(p, h, one_rule(kn, 0, 0, 0, eps_b, 1), 1, {}, {Body{0.05, 0.0}});
    ASSERT_EQ(e.create_bonds(1e-6), 1);
    const double ftol = 1e-9 * kn * R;
    double max_stretch = 0;
    bool broke = false;
    for (int s = 0; s < 2000; ++s) {
        e.step();
        bool found = false;
        const PairView pv = pair_between(e, 0, 1, found);
        ASSERT_TRUE(found);
        ASSERT_LT(pv.r, r0);
        ASSERT_EQ(bond_state(e.bonds(), 0, 1), 0);
        ASSERT_NEAR(pv.fn, kn * (R - pv.r), ftol);
        max_stretch = std::max(max_stretch, pv.r - R);
    }
    // steady drag: kn (r - R) = alpha m v
    bool found = false;
    const PairView pv = pair_between(e, 0, 1, found);
    EXPECT_NEAR(pv.r - R, 50.0 * 1.0 * 0.05 / kn, 1e-3 * 2.5e-4);
    // now jerk the kinematic disc away fast: the bond breaks exactly when r first reaches r0
    e.set_body_velocity(0, 2.0, 0.0);
    for (int s = 0; s < 200 && !broke; ++s) {
        e.step();
        bool f2 = false;
        const PairView q = pair_between(e, 0, 1, f2);
        ASSERT_TRUE(f2);
        const int st = bond_state(e.bonds(), 0, 1);
        if (q.r < r0) {
            ASSERT_EQ(st, 0);
            ASSERT_NEAR(q.fn, kn * (R - q.r), ftol);
        } else {
            ASSERT_EQ(st, 1);
            ASSERT_EQ(q.fn, 0.0);
            broke = true;
        }
    }
    EXPECT_TRUE(broke);
    EXPECT_GT(max_stretch, 0.0);
}
