// Test 5: linear oscillators made of bonds, against their closed forms.
//  (a) a free disc bonded to a kinematic disc, damping alpha, no gravity: x(t) ~ exp(-alpha t / 2)
//      cos(omega_d t), omega_d = sqrt(k/m - alpha^2/4);
//  (b) a 1D chain of n bonded equal discs between two kinematic end discs, started in the shape of
//      its lowest mode: period 2 pi / omega_1, omega_1 = 2 sqrt(k/m) sin(pi / (2 (n + 1))).
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace stratadem;
using namespace stratadem::testing;

TEST(Oscillators, DampedSpringMassDecayAndFrequency)
{
    const double k = 100.0, m = 1.0, alpha = 6.0, radius = 1.0, R = 2 * radius;
    const double omega0 = std::sqrt(k / m);
    const double omega_d = std::sqrt(k / m - 0.25 * alpha * alpha);  // 9.54 rad/s, 4.6% below omega0
    const double amplitude = 0.01 * R;
    const double density = m / (M_PI * radius * radius);
    HostState h = make_particles({{0.0, 0.0, radius}, {R + amplitude, 0.0, radius}}, {density});
    h.body(0) = 0;
    const double dt = 0.002;  // omega0 dt = 0.02
    EngineParams p = quiet_params(dt);
    p.damping = alpha;
    Engine e(p, h, one_rule(k, 0, 0, 0, 0.5, 1), 1, {}, {Body{}});
    ASSERT_EQ(e.create_bonds(2 * amplitude), 1);
    e.refresh_forces();  // create_bonds leaves the forces of the unbonded start in place

    const int nsteps = static_cast<int>(6.5 * 2 * M_PI / omega_d / dt);  // six peaks after the start
    std::vector<double> u;
    u.reserve(nsteps);
    for (int s = 0; s < nsteps; ++s) {
        e.step();
        const ById b = by_id(e);
        u.push_back(b.x[1] - b.x[0] - R);
    }
    ASSERT_EQ(bond_state(e.bonds(), 0, 1), 0);
    const auto peaks = find_peaks(u, dt, dt);
    ASSERT_GE(peaks.size(), 5u);
    std::vector<double> t, logp;
    for (const auto& pk : peaks) {
        ASSERT_GT(pk.second, 0.0);
        t.push_back(pk.first);
        logp.push_back(std::log(pk.second));
    }
    const double decay = -fit_line(t, logp).second;  // alpha / 2
    std::vector<double> index;
    for (std::size_t q = 0; q < t.size(); ++q) index.push_back(static_cast<double>(q));
    const double period = fit_line(index, t).second;
    const double omega = 2 * M_PI / period;
    std::printf(
        "damped oscillator: decay %.6f (alpha/2 = %.6f), omega %.6f (omega_d = %.6f, omega_0 = %.6f), %zu peaks\n",
        decay, 0.5 * alpha, omega, omega_d, omega0, peaks.size());
    EXPECT_NEAR(decay / (0.5 * alpha), 1.0, 0.01);
    EXPECT_NEAR(omega / omega_d, 1.0, 0.01);
}

TEST(Oscillators, ChainLowestModePeriod)
{
    const int n = 20;  // free discs
    const double k = 1.0e4, m = 1.0, radius = 0.5, R = 2 * radius;
    const double density = m / (M_PI * radius * radius);
    const double amplitude = 1.0e-3 * R;
    std::vector<Disc> discs;
    for (int i = 0; i <= n + 1; ++i) {
        const double mode = std::sin(M_PI * i / (n + 1));  // 0 at both ends
        discs.push_back({i * R + amplitude * mode, 0.0, radius});
    }
    HostState h = make_particles(discs, {density});
    h.body(0) = 0;
    h.body(n + 1) = 0;
    const double dt = 0.05 * std::sqrt(m / k);  // omega_max dt = 0.1
    EngineParams p = quiet_params(dt);
    Engine e(p, h, one_rule(k, 0, 0, 0, 0.05, 1), 1, {}, {Body{}});
    ASSERT_EQ(e.create_bonds(0.01 * R), n + 1);
    e.refresh_forces();  // the bond tensions of the mode shape, for the first half-kick

    const double omega1 = 2 * std::sqrt(k / m) * std::sin(M_PI / (2.0 * (n + 1)));
    const double period_theory = 2 * M_PI / omega1;
    const int nsteps = static_cast<int>(5.2 * period_theory / dt);
    std::vector<double> q;  // modal coordinate of the lowest mode
    q.reserve(nsteps);
    for (int s = 0; s < nsteps; ++s) {
        e.step();
        const ById b = by_id(e);
        double sum = 0;
        for (int i = 1; i <= n; ++i) sum += (b.x[i] - i * R) * std::sin(M_PI * i / (n + 1));
        q.push_back(sum);
    }
    EXPECT_EQ(count_broken(e.bonds()), 0);
    const auto crossings = upward_zero_crossings(q, dt, dt);
    ASSERT_GE(crossings.size(), 4u);
    const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    // the other modes are not excited: the modal amplitude stays that of the start
    double qmax = 0;
    for (double v : q) qmax = std::max(qmax, std::fabs(v));
    double q0 = 0;
    for (int i = 1; i <= n; ++i) q0 += amplitude * std::sin(M_PI * i / (n + 1)) * std::sin(M_PI * i / (n + 1));
    std::printf("chain n = %d: period %.6f s (theory %.6f), %zu crossings, |q|max / q0 = %.6f\n", n, period,
                period_theory, crossings.size(), qmax / q0);
    EXPECT_NEAR(period / period_theory, 1.0, 0.01);
    EXPECT_NEAR(qmax / q0, 1.0, 1e-3);
}
