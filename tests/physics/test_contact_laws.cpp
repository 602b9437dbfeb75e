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

} // namespace

// Test 1: an elastic head-on collision without damping returns the kinetic energy.
TEST(ContactLaws, HeadOnCollisionConservesKineticEnergy)
{
    const double kn = 1.0e4;
    // two free unit masses on one spring: omega^2 = 2 kn / m, dt_crit = 2 / omega
    const double dt_crit = 2.0 / std::sqrt(2.0 * kn / 1.0);
    Engine e(quiet_params(0.05 * dt_crit), two_discs(-1.5, 1.5, 1.0, -1.0), one_rule(kn), 1, {}, {});
    EXPECT_NEAR(e.critical_step(1).dt, dt_crit, 1e-12 * dt_crit);
    const double ke0 = kinetic_energy(e.state());
    e.run(4000);  // contact lasts pi/omega ~ 160 steps; they are apart again long before
    const double ke1 = kinetic_energy(e.state());
    EXPECT_LT(velocity_x(e, 0), 0.0);  // they bounced
    EXPECT_GT(velocity_x(e, 1), 0.0);
    EXPECT_NEAR(ke1 / ke0, 1.0, 1e-6) << "relative KE change " << (ke1 - ke0) / ke0;
}
