// Test 9: determinism. The same frictional, bonded, polydisperse pack settling under gravity in a
// walled box, run twice through several hundred steps (many rebuilds and reorders), ends in a
// bit-identical state: a hash of every state array (in id order), the bond flags and the tangential
// history. Nudging one particle by 1e-9 m gives a different hash. The backend's fast force path (the
// serial scatter on Serial) and the portable gather give the same bits, with kinematic particles and a
// moving wall too.
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include "core/geometry/packing.hpp"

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
    bool reordered = false;  //!< slots no longer in id order at the end
};

struct RunOptions {
    double nudge = 0;        //!< m, added to one particle's x
    bool portable = false;   //!< EngineParams::portable_forces
    bool kinematic = false;  //!< the bottom discs and the right wall ride a body moving right and down
};

RunResult run_pack(const RunOptions& o)
{
    const double width = 20.0, height = 16.0;
    Random rng(777);
    const std::vector<Disc> discs = loose_pack(0.0, 0.0, width, height, 0.5, 1.0, 3, 0.8, rng);
    HostState h = make_particles(discs, {1.0 / M_PI}, {});
    for (int i = 0; i < h.n; ++i) {
        h.v(i, 0) = rng.uniform(-1.0, 1.0);
        h.v(i, 1) = rng.uniform(-1.0, 1.0);
        h.layer(i) = static_cast<int>(h.x(i, 1) / 4.0);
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
    // frictional-cohesive, bonded within a layer (rule.bond = 2)
    Engine e(p, h, one_rule(1.0e4, 0.5e4, 0.5, 20.0, 0.01, 2), 1, walls, bodies);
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
    portable.portable = true;
    const RunResult a = run_pack(fast);
    const RunResult b = run_pack(portable);
    std::printf("force paths (%s backend): %d particles, %d bonds (%d broken), %d rebuilds, hash %016llx / %016llx\n",
                Kokkos::DefaultExecutionSpace::name(), a.n, a.bonds, a.broken, a.rebuilds,
                static_cast<unsigned long long>(a.hash), static_cast<unsigned long long>(b.hash));
    EXPECT_GE(a.rebuilds, 8);
    EXPECT_GT(a.bonds, 20);
    EXPECT_GT(a.broken, 0) << "the moving body should break some bonds";
    EXPECT_GT(a.sticking_pairs, 20);
    EXPECT_EQ(a.hash, b.hash) << "the fast force path and the portable gather differ";
    EXPECT_EQ(a.broken, b.broken);
}
