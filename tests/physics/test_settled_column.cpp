// Test 6: a settled column of unbonded, frictionless discs between frictionless walls: when it
// is static, the base carries the whole weight (the side walls can only push horizontally).
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include "core/geometry/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace stratadem;
using namespace stratadem::testing;

TEST(SettledColumn, BaseReactionEqualsWeight)
{
    const double width = 16.0, height = 30.0;  // a narrow box: about 8 mean diameters wide
    const double rmin = 0.8, rmax = 1.2;
    Random rng(20240601);
    const std::vector<Disc> discs = loose_pack(0.0, 0.0, width, height, rmin, rmax, 0, 0.8, rng);
    ASSERT_TRUE(overlap_free(discs, 0.0));
    const double density = 1.0 / M_PI;  // m = r^2 kg
    const HostState h = make_particles(discs, {density});
    double top = 0;
    for (const auto& d : discs) top = std::max(top, d.y + d.r);

    const double kn = 1.0e5;
    auto wall = [kn](double ax, double ay, double bx, double by) {
        WallSegment w;
        w.ax = ax;
        w.ay = ay;
        w.bx = bx;
        w.by = by;
        w.kn = kn;
        return w;
    };
    const std::vector<WallSegment> walls = {wall(-1.0, 0.0, width + 1.0, 0.0),      // base
                                            wall(0.0, -1.0, 0.0, top + 10.0),       // left
                                            wall(width, -1.0, width, top + 10.0)};  // right
    const double m_min = density * M_PI * rmin * rmin;
    EngineParams p;
    p.gx = 0;
    p.gy = -9.81;
    p.damping = 5.0;
    p.dt = 0.15 * std::sqrt(m_min / kn);
    Engine e(p, h, one_rule(kn), 1, walls, {});
    ASSERT_FALSE(e.frictional());
    ASSERT_FALSE(e.bonded());
    ASSERT_LT(p.dt, e.critical_step(6).dt);

    double weight = 0;
    for (int i = 0; i < h.n; ++i) weight += h.mass(i) * 9.81;

    // settle until quasi-static: the fastest disc below 1e-6 m/s
    double vmax = 1e300;
    long steps = 0;
    for (int chunk = 0; chunk < 60 && vmax > 1e-6; ++chunk) {
        e.run(1000);
        steps += 1000;
        vmax = fastest_particle(e.state()).speed;
    }
    ASSERT_LE(vmax, 1e-6) << "the column did not settle in " << steps << " steps";

    double fx = 0, fy = 0, lx = 0, ly = 0, rx = 0, ry = 0;
    wall_reaction(e.state(), e.wall_view(), 0, fx, fy);
    wall_reaction(e.state(), e.wall_view(), 1, lx, ly);
    wall_reaction(e.state(), e.wall_view(), 2, rx, ry);
    std::printf(
        "settled column: %d discs, %ld steps, base Fy %.9e N, weight %.9e N, ratio %.9f, side walls Fx %.4e %.4e "
        "N, vmax %.2e m/s\n",
        h.n, steps, -fy, weight, -fy / weight, lx, rx, vmax);
    EXPECT_NEAR(-fy / weight, 1.0, 1e-3) << "base reaction " << -fy << " N, weight " << weight << " N";
    EXPECT_NEAR(fx, 0.0, 1e-9 * weight) << "a frictionless base takes no shear";
    EXPECT_NEAR(ly, 0.0, 1e-9 * weight) << "a frictionless side wall takes no vertical load";
    EXPECT_NEAR(ry, 0.0, 1e-9 * weight);
    EXPECT_LT(lx, 0.0) << "the pack pushes the left wall outward";
    EXPECT_NEAR(lx, -rx, 1e-3 * std::fabs(lx)) << "side thrusts balance";
    // every disc stays in the box
    const ById b = by_id(e);
    for (int i = 0; i < h.n; ++i) {
        ASSERT_GT(b.x[i], 0.0);
        ASSERT_LT(b.x[i], width);
        ASSERT_GT(b.y[i], 0.0);
    }
}
