// The local (per-particle Gershgorin) critical-step estimate and the power iteration of M^-1 K
// (kernels/time_step.hpp): exact where the bound is tight (two equal discs on one spring, a disc between
// two kinematic ones, a disc on a wall, the interior of a chain), above the true lambda_max of a hex
// block and of a random pack (so its step is never longer than the true critical step), and the
// engine's re-estimate at rebuilds and bonding stops a step that is too long.
#include "core/geometry/packing.hpp"
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

constexpr double kKn = 1.0e6;  // N/m

//! Discs of unit mass (density 1 / (pi r^2)) for radius r.
double unit_density(double r)
{
    return 1.0 / (M_PI * r * r);
}

Engine engine_of(const std::vector<Disc>& discs, double density, const std::vector<PairRule>& rules,
                 const std::vector<WallSegment>& walls = {}, const std::vector<int>& kinematic = {})
{
    HostState h = make_particles(discs, {density});
    for (int i : kinematic) h.body(i) = 0;
    return Engine(quiet_params(1e-6), h, rules, 1, walls,
                  kinematic.empty() ? std::vector<Body>{} : std::vector<Body>{{}});
}

std::vector<Disc> chain(int n, double r, double stretch = 0)
{
    std::vector<Disc> d;
    for (int i = 0; i < n; ++i) d.push_back({i * (2 * r + stretch), 0.0, r});
    return d;
}

}  // namespace

TEST(LocalTimeStep, TwoEqualDiscsOnOneSpringIsExact)
{
    Engine e = engine_of(chain(2, 1.0, 1e-3), unit_density(1.0), one_rule(kKn, 0, 0, 0, 0.1, 1));
    ASSERT_EQ(e.create_bonds(0.01), 1);
    const CriticalStep c = e.critical_step(6, StepEstimate::local);
    const double exact = 2.0 / std::sqrt(2.0 * kKn / 1.0);
    EXPECT_EQ(c.estimate, StepEstimate::local);
    EXPECT_EQ(c.partners, 1);
    // the bond is stretched by 1e-3 m: the geometric stiffness kn |r - R| / r stays below kn
    EXPECT_NEAR(c.dt, exact, 1e-12 * exact);
    EXPECT_NEAR(e.stiffness_eigenvalue(20), 2.0 * kKn, 1e-9 * kKn);
    // the global estimate with Z = 1 is exact here too
    EXPECT_NEAR(e.critical_step(1).dt, exact, 1e-12 * exact);
}

TEST(LocalTimeStep, GeometricStiffnessOfAStretchedBondCountsWhenItExceedsKn)
{
    // ks = kn: the tangential block ks + kn (r - R) / r exceeds kn when the bond is stretched
    const double stretch = 0.02, R = 2.0, r = R + stretch;
    Engine e = engine_of(chain(2, 1.0, stretch), unit_density(1.0), one_rule(kKn, kKn, 0, 0, 0.5, 1));
    ASSERT_EQ(e.create_bonds(0.1), 1);
    const double k = kKn + kKn * stretch / r;
    EXPECT_NEAR(e.critical_step(6, StepEstimate::local).lambda, 2.0 * k, 1e-9 * k);
}

TEST(LocalTimeStep, ChainInteriorAndFiniteChainTrueValue)
{
    const int n = 32;
    Engine e = engine_of(chain(n, 10.0), unit_density(10.0), one_rule(kKn, 0, 0, 0, 0.01, 1));
    ASSERT_EQ(e.create_bonds(0.01), n - 1);
    const CriticalStep c = e.critical_step(6, StepEstimate::local);
    EXPECT_NEAR(c.dt, 1.0 / std::sqrt(kKn), 1e-12 / std::sqrt(kKn));  // interior row: 4 k / m
    EXPECT_EQ(c.partners, 2);
    // free chain: omega_max = 2 sqrt(k/m) cos(pi / 2N); the power iteration finds it from below
    const double exact = 4.0 * kKn * std::pow(std::cos(M_PI / (2 * n)), 2);
    const double power = e.stiffness_eigenvalue(4000);
    std::printf("chain of %d: local lambda %.6e, power %.6e, exact %.6e\n", n, c.lambda, power, exact);
    EXPECT_LE(power, exact * (1 + 1e-12));
    EXPECT_NEAR(power, exact, 1e-4 * exact);
    EXPECT_GE(c.lambda, power);
}

TEST(LocalTimeStep, KinematicPartnersKeepOnlyTheDiagonal)
{
    // a free disc between two kinematic ones: lambda = 2 k / m exactly; the global bound (Z = 2) agrees
    Engine e = engine_of(chain(3, 1.0), unit_density(1.0), one_rule(kKn, 0, 0, 0, 0.01, 1), {}, {0, 2});
    ASSERT_EQ(e.create_bonds(0.01), 2);
    const CriticalStep c = e.critical_step(6, StepEstimate::local);
    EXPECT_NEAR(c.lambda, 2.0 * kKn, 1e-9 * kKn);
    EXPECT_EQ(c.id, 1);
    EXPECT_NEAR(e.stiffness_eigenvalue(20), 2.0 * kKn, 1e-9 * kKn);
}

TEST(LocalTimeStep, WallAddsItsStiffnessToTheDiagonal)
{
    const double kw = 3.0e6;
    WallSegment floor;
    floor.ax = -10;
    floor.bx = 10;
    floor.kn = kw;
    Engine e = engine_of({{0.0, 0.999, 1.0}}, unit_density(1.0), one_rule(kKn), {floor});
    const CriticalStep c = e.critical_step(6, StepEstimate::local);
    EXPECT_NEAR(c.lambda, kw, 1e-9 * kw);  // overlap 1e-3 m: the geometric term stays below 1
    EXPECT_EQ(c.partners, 1);
    EXPECT_NEAR(e.stiffness_eigenvalue(20), kw, 1e-9 * kw);
    // a centre (almost) on a straight wall: the wall's normal does not turn, no geometric stiffness
    Engine on = engine_of({{0.0, 1e-12, 1.0}}, unit_density(1.0), one_rule(kKn), {floor});
    EXPECT_NEAR(on.critical_step(6, StepEstimate::local).lambda, kw, 1e-9 * kw);
    // at the wall's end point it is a point contact: the geometric term counts, capped at kn
    Engine end = engine_of({{10.0 + 1e-9, 1e-9, 1.0}}, unit_density(1.0), one_rule(kKn), {floor});
    EXPECT_NEAR(end.critical_step(6, StepEstimate::local).lambda, kw, 1e-9 * kw);
    // a wall farther than r + skin carries nothing: no partner at all, so the engine falls back to the global estimate
    Engine far = engine_of({{0.0, 1.5, 1.0}}, unit_density(1.0), one_rule(kKn), {floor});
    EXPECT_EQ(local_critical_step({far.state(),
                                   far.neighbours(),
                                   far.pair_bond(),
                                   far.bonds().broken,
                                   {},
                                   1,
                                   far.wall_view(),
                                   1,
                                   far.neighbours().skin})
                  .lambda,
              0.0);
    EXPECT_EQ(far.critical_step(6, StepEstimate::local).estimate, StepEstimate::global);
}

TEST(LocalTimeStep, HexBlockBoundIsAboveTheTrueValue)
{
    // ks = 0: every interior row gives 12 kn / m (as the global bound); the infinite lattice has 6 kn / m
    const std::vector<Disc> hex = hex_block(8, 8, 10.0, 0.0, 0.0);
    for (const double ks : {0.0, kKn}) {
        Engine e = engine_of(hex, unit_density(10.0), one_rule(kKn, ks, 0, 0, 0.01, 1));
        ASSERT_GT(e.create_bonds(0.01), 150);
        const CriticalStep c = e.critical_step(6, StepEstimate::local);
        const double power = e.stiffness_eigenvalue(3000);
        std::printf("hex 8 x 8, ks = %g kn: local lambda %.4f kn/m, power %.4f kn/m, global %.4f kn/m\n", ks / kKn,
                    c.lambda / kKn, power / kKn, 4.0 / std::pow(e.critical_step(6).dt, 2) / kKn);
        EXPECT_NEAR(c.lambda, 12.0 * kKn, 1e-9 * kKn);
        EXPECT_GE(c.lambda, power);
        // the true value of the lattice: 6 kn/m with ks = 0, 9 kn/m with ks = kn (the 8 x 8 block a little below)
        const double lattice = ks == 0 ? 6.0 : 9.0;
        EXPECT_LE(power, lattice * kKn * (1 + 1e-9));
        EXPECT_GT(power, 0.9 * lattice * kKn);
        // global: 2 Z (kn + ks) / m; local uses max(kn, ks), sqrt 2 longer when ks = kn
        EXPECT_NEAR(c.dt / e.critical_step(6).dt, ks == 0 ? 1.0 : std::sqrt(2.0), 1e-9);
    }
}

TEST(LocalTimeStep, RandomPackWithWallsNeverExceedsTheTrueCriticalStep)
{
    Random rng(7);
    const std::vector<Disc> pack = loose_pack(0, 0, 60, 40, 0.5, 2.0, 4, 0.8, rng);
    std::vector<WallSegment> walls{soft_wall(-1, 0, 61, 0), soft_wall(0, -1, 0, 50), soft_wall(60, -1, 60, 50)};
    for (auto& w : walls) w.kn = 5.0 * kKn;  // stiffer than the pairs: the wall rows matter
    PairRule rule = one_rule(kKn, 0.6 * kKn, 0.5, 0, 0.01, 1)[0];
    Engine e = engine_of(pack, 2500.0, {rule}, walls, {0, 1, 2});
    const int bonds = e.create_bonds(0.3);  // the pack as placed: bonded where near, the rest within the skin or not
    ASSERT_GT(bonds, 20);
    const CriticalStep local = e.critical_step(6, StepEstimate::local);
    const CriticalStep global = e.critical_step(6);
    const double power = e.stiffness_eigenvalue(2000);
    std::printf("pack of %d, %d bonds: local dt %.4e s, global %.4e s, power-iteration dt %.4e s\n", e.state().n, bonds,
                local.dt, global.dt, 2.0 / std::sqrt(power));
    ASSERT_GT(power, 0);
    EXPECT_GE(local.lambda, power) << "the local bound must be above the largest eigenvalue";
    EXPECT_LE(local.dt, 2.0 / std::sqrt(power));
    EXPECT_GE(local.dt, global.dt) << "on this pack the local bound is the longer step";
}

TEST(LocalTimeStep, PowerIterationIsDeterministic)
{
    Engine e = engine_of(hex_block(6, 6, 1.0, 0, 0), unit_density(1.0), one_rule(kKn, 0.3 * kKn, 0, 0, 0.01, 1));
    e.create_bonds(0.01);
    const double a = e.stiffness_eigenvalue(500), b = e.stiffness_eigenvalue(500);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

TEST(LocalTimeStep, ReEstimateAtBondingStopsAStepThatIsTooLong)
{
    Engine e = engine_of(hex_block(6, 6, 1.0, 0, 0), unit_density(1.0), one_rule(kKn, 0, 0, 0, 0.01, 1));
    const double dt = 1.2 * 2.0 / std::sqrt(12.0 * kKn);  // above the bonded block's local estimate
    e.set_time_step(dt);
    StepCheck check;
    check.on = true;
    check.estimate = StepEstimate::local;
    e.check_time_step(check);
    std::string message;
    try {
        e.create_bonds(0.01);
        FAIL() << "bonding with dt = 1.2 x the local estimate passed the re-estimate";
    } catch (const GuardError& err) {
        message = err.what();
    }
    std::printf("%s\n", message.c_str());
    EXPECT_NE(message.find("above the critical step"), std::string::npos) << message;
    EXPECT_NE(message.find("re-estimated at the bond creation"), std::string::npos) << message;
    EXPECT_NE(message.find("local estimate: particle id"), std::string::npos) << message;
    EXPECT_EQ(e.time_step_check().evaluations, 1);
    // at 0.9 of it the same bonding passes, and a rebuild re-estimates again
    Engine ok = engine_of(hex_block(6, 6, 1.0, 0, 0), unit_density(1.0), one_rule(kKn, 0, 0, 0, 0.01, 1));
    ok.set_time_step(0.9 * 2.0 / std::sqrt(12.0 * kKn));
    ok.check_time_step(check);
    EXPECT_NO_THROW(ok.create_bonds(0.01));
    ok.append_particles(make_particles({{20.0, 20.0, 1.0}}, {unit_density(1.0)}));
    EXPECT_EQ(ok.time_step_check().evaluations, 2);
    EXPECT_NEAR(ok.time_step_check().smallest, 2.0 / std::sqrt(12.0 * kKn), 1e-12);
}

TEST(LocalTimeStep, ReEstimateWithoutBondsIgnoresTheStaleBondTable)
{
    // create_bonds with no bonding rule leaves a pair-to-bond table that rebuilds do not refresh
    // (no bonds): the re-estimate after a rebuild with more pairs must not read it (it crashed)
    Engine e = engine_of(hex_block(4, 4, 1.0, 0, 0), unit_density(1.0), one_rule(kKn));
    ASSERT_EQ(e.create_bonds(0.01), 0);
    e.set_time_step(1e-6);
    for (const StepEstimate est : {StepEstimate::global, StepEstimate::local}) {
        StepCheck check = e.time_step_check();
        check.on = true;
        check.estimate = est;
        e.check_time_step(check);
        std::vector<Disc> more = hex_block(4, 4, 1.0, 0, 0);  // on top: the lattice continues
        for (auto& d : more) d.y += 4 * std::sqrt(3.0) * (est == StepEstimate::global ? 1 : 2);
        EXPECT_NO_THROW(e.append_particles(make_particles(more, {unit_density(1.0)})));
    }
    EXPECT_EQ(e.time_step_check().evaluations, 2);
    EXPECT_NEAR(e.time_step_check().smallest, 2.0 / std::sqrt(12.0 * kKn), 1e-12);  // both: Z = 6, 12 kn / m
}
