// Verification of the pair laws (eqs. 1 and 2) on two discs.
#include "../support/engine_fixtures.hpp"

#include "kernels/diagnostics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

// Two equal free discs of radius 1 m (density chosen so m = 1 kg) at centres x1, x2.
HostState two_discs(double x1, double x2, double v1, double v2)
{
    const double density = 1.0 / M_PI;
    HostState h = make_particles({{x1, 0, 1.0}, {x2, 0, 1.0}}, {density});
    h.v(0, 0) = v1;
    h.v(1, 0) = v2;
    return h;
}

double velocity_x(const Engine& e, std::int64_t id)
{
    auto h = to_host(e.state());
    for (int i = 0; i < h.n; ++i)
        if (h.id(i) == id) return h.v(i, 0);
    return NAN;
}

}  // namespace

// Relative change of kinetic energy over one head-on collision at dt = fraction of critical.
double collision_energy_error(double fraction)
{
    const double kn = 1.0e4;
    // two free unit masses on one spring: omega^2 = 2 kn / m, dt_crit = 2 / omega
    const double dt_crit = 2.0 / std::sqrt(2.0 * kn / 1.0);
    Engine e(quiet_params(fraction * dt_crit), two_discs(-1.5, 1.5, 1.0, -1.0), one_rule(kn), 1, {}, {});
    EXPECT_NEAR(e.critical_step(1).dt, dt_crit, 1e-12 * dt_crit);
    const double ke0 = kinetic_energy(e.state());
    e.run(static_cast<long>(4.0 / (fraction * dt_crit)));  // contact lasts pi/omega: long apart again by then
    EXPECT_LT(velocity_x(e, 0), 0.0);                      // they bounced
    EXPECT_GT(velocity_x(e, 1), 0.0);
    return (kinetic_energy(e.state()) - ke0) / ke0;
}

// Test 1: an elastic head-on collision without damping returns the kinetic energy. Velocity-Verlet
// is symplectic, but eq. 1 has a kink at first contact, so the error after a collision is of order
// (omega dt)^2 rather than zero: it is bounded by (omega dt)^2 / 4 and converges at second order or
// better; 1e-6 is reached at dt = 0.001 of critical (at 0.05 of critical it is about 1.5e-3).
TEST(ContactLaws, HeadOnCollisionConservesKineticEnergy)
{
    const double coarse = collision_energy_error(0.05), fine = collision_energy_error(0.005);
    const double omega_dt = 2.0 * 0.05;  // omega dt at 0.05 of dt_crit = 2 / omega
    EXPECT_LT(std::abs(coarse), omega_dt * omega_dt / 4);
    EXPECT_LT(std::abs(fine), std::abs(coarse) / 100.0) << "second-order convergence: " << coarse << " -> " << fine;
    EXPECT_LT(std::abs(collision_energy_error(0.001)), 1e-6);
}
