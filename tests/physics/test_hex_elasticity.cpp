// Test 4: elastic constants of a bonded hexagonal block (SCIENCE.md §6): with ks = 0,
// E = 2 kn / sqrt(3) and nu = 1/3 per metre of thickness.
//
// A 40 x 12 block of equal discs, all bonded, is compressed to 1e-4 uniaxial strain between two
// frictionless walls (each on a body moving inward), free top and bottom, then the walls stop and
// the block relaxes with damping until it is static. Stress = wall reaction / (rows sqrt(3) R);
// strains = least-squares affine fit of the displacements of the particles in the middle half.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include "core/geometry/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace stratadem;
using namespace stratadem::testing;

TEST(HexElasticity, YoungModulusAndPoissonRatioOfBondedHexBlock)
{
    const int cols = 40, rows = 12;
    const double R = 1.0, kn = 1.0e4;
    const double density = 1.0 / (M_PI * R * R);  // m = 1 kg
    const std::vector<Disc> discs = hex_block(rows, cols, R, 0.0, 0.0);
    const HostState h = make_particles(discs, {density});

    // even rows span x in [-R, (2 cols - 1) R], odd rows [0, 2 cols R]: walls at -R and 2 cols R
    const double x_left = -R, x_right = 2.0 * cols * R;
    const double length = x_right - x_left;
    const double height = rows * std::sqrt(3.0) * R;
    const double strain = 1.0e-4;
    WallSegment left, right;
    left.ax = left.bx = x_left;
    right.ax = right.bx = x_right;
    left.ay = right.ay = -10 * R;
    left.by = right.by = height + 10 * R;
    left.kn = right.kn = kn;
    left.body = 0;
    right.body = 1;

    const double dt = 0.3 * std::sqrt(1.0 / kn);
    EngineParams p = quiet_params(dt);
    // The walls touch the even rows on the left and the odd rows on the right, a couple that tilts
    // the block slightly (~1.4e-5 rad) through a slow mode (~1.5 rad/s); alpha = 3 damps it and the
    // bar mode (omega_1 = pi c / L ~ 7.9 rad/s) quickly.
    p.damping = 3.0;
    const double load_time = 1.0;
    const long load_steps = std::lround(load_time / dt);
    const double v_wall = 0.5 * strain * length / (load_steps * dt);
    Engine e(p, h, one_rule(kn, 0, 0, 0, 0.01, 1), 1, {left, right}, {Body{v_wall, 0}, Body{-v_wall, 0}});
    // every touching pair of the lattice is bonded: 3 per disc minus the edges
    const int expected_bonds = rows * (cols - 1) + (rows - 1) * (2 * cols - 1);
    ASSERT_EQ(e.create_bonds(1e-6 * R), expected_bonds);
    ASSERT_EQ(e.critical_step(1).measured, 6);
    ASSERT_LT(dt, e.critical_step(1).dt);

    e.run(load_steps);
    e.set_body_velocity(0, 0, 0);
    e.set_body_velocity(1, 0, 0);
    const double shortening = e.bodies()[0].dx - e.bodies()[1].dx;
    ASSERT_NEAR(shortening / length, strain, 1e-3 * strain);

    // relax until static
    const double work_scale = 0.5 * (2 * kn / std::sqrt(3.0)) * strain * strain * length * height;  // elastic energy
    double ke = 0;
    for (int chunk = 0; chunk < 24; ++chunk) {
        e.run(250);
        ke = kinetic_energy(e.state());
        if (ke < 1e-12 * work_scale) break;
    }
    ASSERT_LT(ke, 1e-12 * work_scale) << "the block did not come to rest";
    EXPECT_EQ(count_broken(e.bonds()), 0);

    // stress from the wall reactions (the two must balance when static)
    double flx = 0, fly = 0, frx = 0, fry = 0;
    wall_reaction(e.state(), e.wall_view(), 0, flx, fly);
    wall_reaction(e.state(), e.wall_view(), 1, frx, fry);
    ASSERT_LT(flx, 0.0) << "the block must push the left wall outward";
    EXPECT_NEAR(flx, -frx, 1e-6 * std::fabs(flx));
    const double sigma = 0.5 * (frx - flx) / height;

    // strains from the displacements of the middle half
    const ById b = by_id(e);
    std::vector<double> X, Y, ux, uy;
    for (std::size_t k = 0; k < discs.size(); ++k) {
        if (discs[k].x < x_left + 0.25 * length || discs[k].x > x_left + 0.75 * length) continue;
        X.push_back(discs[k].x);
        Y.push_back(discs[k].y);
        ux.push_back(b.x[k] - discs[k].x);
        uy.push_back(b.y[k] - discs[k].y);
    }
    const AffineFit fit = fit_affine(X, Y, ux, uy);
    const double exx = fit.G[0], eyy = fit.G[3];
    ASSERT_LT(exx, 0.0);
    const double E = sigma / -exx;
    const double nu = -eyy / exx;
    const double E_theory = 2.0 * kn / std::sqrt(3.0);
    std::printf("hex block: exx %.6e eyy %.6e (shear %.3e %.3e) sigma %.6e Pa  E %.6e (theory %.6e, ratio %.5f)  "
                "nu %.5f\n",
                exx, eyy, fit.G[1], fit.G[2], sigma, E, E_theory, E / E_theory, nu);
    EXPECT_NEAR(E / E_theory, 1.0, 0.01) << "E = " << E << " Pa, theory " << E_theory;
    EXPECT_NEAR(nu, 1.0 / 3.0, 0.01 / 3.0) << "nu = " << nu;
}
