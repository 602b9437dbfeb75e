// Test 8: the critical time step. Two equal free discs on one bond (omega^2 = 2 k / m, for which
// Engine::critical_step(1) is exact): 0.9 of critical stays bounded for 1e5 steps; 1.1 of critical
// diverges and the stability guard stops Engine::run with a GuardError that names the step and
// the particle.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

constexpr double kKn = 1.0e4, kRadius = 1.0, kR = 2 * kRadius, kAmplitude = 1.0e-3;

EngineParams guarded(double dt)
{
    EngineParams p = quiet_params(dt);
    p.guard_max_speed = 100.0;  // m/s; the pair starts at ~0.07 m/s
    p.guard_every = 2;
    return p;
}

//! Two 1 kg discs bonded at a stretch of 2 * amplitude, at rest. The bond never breaks (eps_b = 10).
Engine bonded_pair(double dt_fraction, double& dt_crit)
{
    const double density = 1.0 / (M_PI * kRadius * kRadius);
    const HostState h = make_particles({{-kAmplitude, 0.0, kRadius}, {kR + kAmplitude, 0.0, kRadius}}, {density});
    Engine e(guarded(1.0), h, one_rule(kKn, 0, 0, 0, 10.0, 1), 1, {}, {});
    if (e.create_bonds(4 * kAmplitude) != 1) throw std::runtime_error("bond not created");
    // create_bonds does not recompute the forces: without this the first half-kick would use the
    // unbonded force (zero), a start that is not "at rest" for Verlet (amplitude x 1/cos(theta/2))
    e.refresh_forces();
    dt_crit = e.critical_step(1).dt;
    e.set_time_step(dt_fraction * dt_crit);
    return e;
}

}  // namespace

TEST(TimeStep, CriticalStepOfTwoBodySpringIsExact)
{
    double dt_crit = 0;
    Engine e = bonded_pair(0.5, dt_crit);
    EXPECT_EQ(e.critical_step(1).measured, 1);
    EXPECT_NEAR(dt_crit, 2.0 / std::sqrt(2.0 * kKn / 1.0), 1e-12 * dt_crit);
}

TEST(TimeStep, NinetyPercentOfCriticalStaysBounded)
{
    double dt_crit = 0;
    Engine e = bonded_pair(0.9, dt_crit);
    const long nsteps = 100000;
    double max_stretch = 0;
    ASSERT_NO_THROW({
        for (long s = 0; s < nsteps; ++s) {
            e.step();  // the guard runs inside every guard_every steps
            const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.state().x);
            max_stretch = std::max(max_stretch, std::fabs(std::fabs(x(1, 0) - x(0, 0)) - kR));
        }
    });
    EXPECT_EQ(e.step_count(), nsteps);
    EXPECT_EQ(bond_state(e.bonds(), 0, 1), 0);
    // Verlet from rest keeps the position amplitude of the initial stretch exactly (x_n = A cos(n theta))
    std::printf("0.9 dt_crit: max |r - R| over 1e5 steps %.6e m, initial %.6e m\n", max_stretch, 2 * kAmplitude);
    EXPECT_LE(max_stretch, 2 * kAmplitude * (1 + 1e-6));
    const ById b = by_id(e);
    EXPECT_LT(std::hypot(b.vx[0], b.vy[0]), 1.0);
    EXPECT_NEAR(b.x[0] + b.x[1], kR, 1e-9) << "the centre of mass must stay put";
}

TEST(TimeStep, HundredTenPercentOfCriticalTripsTheGuard)
{
    double dt_crit = 0;
    Engine e = bonded_pair(1.1, dt_crit);
    std::string message;
    try {
        e.run(100000);
        FAIL() << "1.1 dt_crit ran 1e5 steps without the guard tripping";
    } catch (const GuardError& err) {
        message = err.what();
    }
    std::printf("guard: %s\n", message.c_str());
    // it diverges fast (|lambda| = 2.4 per step): caught within a few tens of steps, before the
    // bond (r0 = 11 R) could break and hide the instability
    EXPECT_LT(e.step_count(), 100);
    EXPECT_EQ(e.step_count() % 2, 0) << "the guard runs every guard_every = 2 steps";
    EXPECT_EQ(bond_state(e.bonds(), 0, 1), 0);
    const std::string step = "step " + std::to_string(e.step_count());
    EXPECT_NE(message.find(step), std::string::npos) << "message must name the step: " << message;
    EXPECT_TRUE(std::regex_search(message, std::regex("particle id [01]\\b")))
        << "message must name the particle: " << message;
    EXPECT_NE(message.find("100"), std::string::npos) << "message should give the speed limit";
}
