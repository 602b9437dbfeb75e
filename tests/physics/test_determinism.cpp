// Test 9: determinism. The same frictional, bonded, polydisperse pack settling under gravity in a
// walled box, run twice through several hundred steps (many rebuilds and reorders), ends in a
// bit-identical state: a hash of every state array (in id order), the bond flags and the tangential
// history. Nudging one particle by 1e-9 m gives a different hash. The backend's fast force path (the
// serial scatter on Serial, and a rule read once for a block of pairs that share it) and the portable
// reference path (each pair looks its rule up; the per-particle gather) give the same bits, with two
// materials, kinematic particles and a moving wall too.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include "core/geometry/packing.hpp"
#include "kernels/forces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

struct RunResult {
    std::uint64_t hash = 0;
    int rebuilds = 0;
    int bonds = 0, broken = 0;
    int sticking_pairs = 0;  //!< listed pairs with a nonzero tangential history at the end
    int n = 0;
    bool reordered = false;                   //!< slots no longer in id order at the end
    int shared_blocks = 0, mixed_blocks = 0;  //!< blocks of pairs with one rule / several, at the end
};

struct RunOptions {
    double nudge = 0;            //!< m, added to one particle's x
    bool portable = false;       //!< EngineParams::portable_forces
    bool kinematic = false;      //!< the bottom discs and the right wall ride a body moving right and down
    bool two_materials = false;  //!< the discs above y = 12 m are a second, stiffer and less frictional material
    double width = 20.0;         //!< m (wider: more pairs, so several blocks of pairs)
};

//! The pack's pair rules: frictional-cohesive, bonded within a layer (rule.bond = 2); with two
//! materials, the second one and the pairs across them differ in every parameter.
std::vector<PairRule> pack_rules(bool two_materials)
{
    const std::vector<PairRule> one = one_rule(1.0e4, 0.5e4, 0.5, 20.0, 0.01, 2);
    if (!two_materials) return one;
    PairRule stiff = one[0], across = one[0];
    stiff.kn = 1.5e4, stiff.ks = 0.7e4, stiff.mu = 0.3, stiff.c0 = 10.0, stiff.eps_b = 0.02;
    across.kn = 1.2e4, across.ks = 0.6e4, across.mu = 0.4, across.c0 = 5.0, across.eps_b = 0.005;
    return {one[0], across, across, stiff};
}

RunResult run_pack(const RunOptions& o)
{
    const double width = o.width, height = 16.0;
    Random rng(777);
    const std::vector<Disc> discs = loose_pack(0.0, 0.0, width, height, 0.5, 1.0, 3, 0.8, rng);
    HostState h = make_particles(discs, {1.0 / M_PI}, {});
    for (int i = 0; i < h.n; ++i) {
        h.v(i, 0) = rng.uniform(-1.0, 1.0);
        h.v(i, 1) = rng.uniform(-1.0, 1.0);
        h.layer(i) = static_cast<int>(h.x(i, 1) / 4.0);
        if (o.two_materials && h.x(i, 1) > 12.0) h.material(i) = 1;
    }
    h.x(h.n / 2, 0) += o.nudge;
    if (o.kinematic)
        for (int i = 0; i < h.n; ++i) h.body(i) = h.x(i, 1) < 2.0 ? 0 : -1;
    double top = 0;
    for (const auto& d : discs) top = std::max(top, d.y + d.r);
    std::vector<WallSegment> walls = {soft_wall(-1, 0, width + 1, 0), soft_wall(0, -1, 0, top + 5),
                                      soft_wall(width, -1, width, top + 5)};
    if (o.kinematic) walls[2].body = 0;
    const std::vector<Body> bodies = o.kinematic ? std::vector<Body>{{0.5, -0.2, 0, 0}} : std::vector<Body>{};
    EngineParams p;
    p.gx = 0;
    p.gy = -9.81;
    p.damping = 1.0;
    p.dt = 2.0e-3;  // 0.4 sqrt(m_min / kn); 600 steps = 1.2 s: the pack lands and packs
    p.reorder_every = 2;
    p.cohesion_in_cap = true;
    p.portable_forces = o.portable;
    Engine e(p, h, pack_rules(o.two_materials), o.two_materials ? 2 : 1, walls, bodies);
    RunResult r;
    r.n = h.n;
    r.bonds = e.create_bonds(0.05);
    e.run(600);
    r.rebuilds = e.rebuild_count();
    r.broken = count_broken(e.bonds());
    const auto& hist = e.tangential_history();
    auto hh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hist);
    for (int k = 0; k < static_cast<int>(hh.extent(0)); ++k) r.sticking_pairs += hh(k) != 0.0 ? 1 : 0;
    const HostState end = to_host(e.state());
    for (int i = 0; i < end.n; ++i) r.reordered = r.reordered || end.id(i) != i;
    auto rule = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.block_rule());
    for (int b = 0; b < static_cast<int>(rule.extent(0)); ++b) (rule(b) >= 0 ? r.shared_blocks : r.mixed_blocks)++;
    r.hash = hash_engine_state(e);
    return r;
}

}  // namespace

TEST(Determinism, SameSetUpGivesBitIdenticalState)
{
    const RunResult a = run_pack({});
    const RunResult b = run_pack({});
    std::printf("determinism: %d particles, %d bonds (%d broken), %d rebuilds, %d pairs with friction history, hash "
                "%016llx\n",
                a.n, a.bonds, a.broken, a.rebuilds, a.sticking_pairs, static_cast<unsigned long long>(a.hash));
    // the run must exercise what can break determinism: rebuilds with reorders, bonds, friction
    EXPECT_GE(a.rebuilds, 8);
    EXPECT_TRUE(a.reordered) << "the particles were never reordered";
    EXPECT_GT(a.bonds, 20);
    EXPECT_GT(a.sticking_pairs, 20);
    EXPECT_EQ(a.hash, b.hash) << "two identical runs differ";
    EXPECT_EQ(a.rebuilds, b.rebuilds);
    EXPECT_EQ(a.broken, b.broken);
}

TEST(Determinism, NudgedParticleGivesDifferentState)
{
    const RunResult a = run_pack({});
    RunOptions nudged;
    nudged.nudge = 1.0e-9;
    const RunResult c = run_pack(nudged);
    EXPECT_NE(a.hash, c.hash) << "a 1e-9 m nudge left the final state unchanged";
}

TEST(Determinism, FastForcePathGivesTheBitsOfThePortableGather)
{
    RunOptions fast, portable;
    fast.kinematic = portable.kinematic = true;
    fast.two_materials = portable.two_materials = true;
    fast.width = portable.width = 60.0;
    portable.portable = true;
    const RunResult a = run_pack(fast);
    const RunResult b = run_pack(portable);
    std::printf("force paths (%s backend): %d particles, %d bonds (%d broken), %d rebuilds, %d blocks of pairs with "
                "a shared rule and %d mixed, hash %016llx / %016llx\n",
                Kokkos::DefaultExecutionSpace::name(), a.n, a.bonds, a.broken, a.rebuilds, a.shared_blocks,
                a.mixed_blocks, static_cast<unsigned long long>(a.hash), static_cast<unsigned long long>(b.hash));
    // both kinds of block are exercised (blocks hold pair_block pairs: one each on a device)
    EXPECT_GT(a.shared_blocks, 0);
    if (pair_block > 1) {
        EXPECT_GT(a.mixed_blocks, 0);
    }
    EXPECT_EQ(b.shared_blocks, 0) << "the reference path looks every pair's rule up";
    EXPECT_GE(a.rebuilds, 8);
    EXPECT_GT(a.bonds, 20);
    EXPECT_GT(a.broken, 0) << "the moving body should break some bonds";
    EXPECT_GT(a.sticking_pairs, 20);
    EXPECT_EQ(a.hash, b.hash) << "the fast force path and the portable gather differ";
    EXPECT_EQ(a.broken, b.broken);
}
