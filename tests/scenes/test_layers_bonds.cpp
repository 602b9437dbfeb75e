// Layer ids by height (assign_layers_by_height) and the within-layer bond rule (Engine::create_bonds
// with PairRule bond = 2), checked exactly against a brute-force expectation on a small hand-made pack.
#include "core/geometry/packing.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "kernels/engine.hpp"
#include "kernels/particles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace stratadem {
namespace {

using IdPair = std::pair<std::int64_t, std::int64_t>;

constexpr int kRows = 6, kCols = 10;
constexpr double kR = 1.0;
const double kRowStep = std::sqrt(3.0) * kR;
// layers two rows thick, the origin half a radius below row 0 so no centre lies on a boundary:
// rows 0-1 -> layer 0, 2-3 -> 1, 4-5 -> 2
const double kY0 = -0.5, kThickness = 2 * std::sqrt(3.0) * kR;
constexpr double kTolerance = 1e-6;  // m: bond when gap < tolerance
constexpr int kKinematicLayer = 0;   // preset layer of the kinematic discs (left as is)

//! A hexagonal block, rows of touching discs; columns 0-4 material 0, 5-9 material 1 (both
//! within-layer bonding, no bonds between them). Extras below row 0: one free disc of material 0
//! below y0 (its layer clamps to 0) and two touching kinematic discs (body 0, material 1). One disc
//! of row 2 is shifted right by 0.05 m: a gap to its left neighbour, an overlap to its right one.
struct Pack {
    HostState h;
    std::vector<int> row;  //!< row of each disc (-1 for the extras)
    int kinematic_first = 0;
};

Pack make_pack()
{
    std::vector<Disc> discs = hex_block(kRows, kCols, kR, 0.0, 0.0);
    std::vector<int> material, row;
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kCols; ++i) {
            material.push_back(i < kCols / 2 ? 0 : 1);
            row.push_back(j);
        }
    discs[2 * kCols + 2].x += 0.05;
    discs.push_back({5.0, -kRowStep, kR});  // free, below y0, touches (4, 0) and (6, 0)
    material.push_back(0);
    row.push_back(-1);
    const int kin = static_cast<int>(discs.size());
    discs.push_back({11.0, -kRowStep, kR});  // kinematic, touch row 0 discs at x = 10, 12 and 14
    discs.push_back({13.0, -kRowStep, kR});
    material.push_back(1);
    material.push_back(1);
    row.push_back(-1);
    row.push_back(-1);
    Pack p;
    p.h = make_particles(discs, {2500.0, 2500.0}, material);
    p.h.body(kin) = 0;
    p.h.body(kin + 1) = 0;
    p.h.layer(kin) = kKinematicLayer;
    p.h.layer(kin + 1) = kKinematicLayer;
    // layers not yet assigned: put something wrong in to see it replaced
    for (int i = 0; i < kin; ++i) p.h.layer(i) = 77;
    p.row = row;
    p.kinematic_first = kin;
    return p;
}

std::vector<PairRule> rules(int bond0, int bond1, int cross)
{
    PairRule a, b, c;
    a.kn = 1e6;
    a.eps_b = 0.01;
    a.bond = bond0;
    b = a;
    b.kn = 2e6;
    b.bond = bond1;
    c = a;
    c.bond = cross;
    return {a, c, c, b};
}

std::unique_ptr<Engine> make_engine(const Pack& p, const std::vector<PairRule>& table)
{
    EngineParams ep;
    ep.dt = 1e-4;
    return std::make_unique<Engine>(ep, p.h, table, 2, std::vector<WallSegment>{}, std::vector<Body>{Body{}});
}

//! Host copy indexed by id.
struct ById {
    std::vector<double> x, y, r;
    std::vector<int> layer, material, body;
};
ById by_id(const Engine& e)
{
    const HostState h = to_host(e.state());
    ById b;
    b.x.resize(h.n);
    b.y = b.r = b.x;
    b.layer.resize(h.n);
    b.material = b.body = b.layer;
    for (int i = 0; i < h.n; ++i) {
        const auto k = static_cast<std::size_t>(h.id(i));
        b.x[k] = h.x(i, 0);
        b.y[k] = h.x(i, 1);
        b.r[k] = h.radius(i);
        b.layer[k] = h.layer(i);
        b.material[k] = h.material(i);
        b.body[k] = h.body(i);
    }
    return b;
}

std::set<IdPair> bond_set(const Bonds& bonds)
{
    std::set<IdPair> out;
    if (bonds.count == 0) return out;
    auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.a);
    auto b = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.b);
    for (int k = 0; k < bonds.count; ++k) out.insert({std::min(a(k), b(k)), std::max(a(k), b(k))});
    return out;
}

//! Touching (gap below the tolerance) pairs by brute force, with the rule written out: same
//! material (materials 0-1 never bond), same layer, not both kinematic, not both ids below min_id.
std::set<IdPair> expected_bonds(const ById& s, std::int64_t min_id = 0)
{
    std::set<IdPair> out;
    const auto n = static_cast<std::int64_t>(s.x.size());
    for (std::int64_t i = 0; i < n; ++i)
        for (std::int64_t j = i + 1; j < n; ++j) {
            const double gap = std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) - (s.r[i] + s.r[j]);
            if (!(gap < kTolerance)) continue;
            if (s.material[i] != s.material[j] || s.layer[i] != s.layer[j]) continue;
            if (s.body[i] >= 0 && s.body[j] >= 0) continue;
            if (i < min_id && j < min_id) continue;
            out.insert({i, j});
        }
    return out;
}

TEST(Layers, AssignedByHeightExactly)
{
    const Pack p = make_pack();
    auto e = make_engine(p, rules(2, 2, 0));
    assign_layers_by_height(*e, kY0, kThickness);
    const ById s = by_id(*e);
    int per_layer[3] = {0, 0, 0};
    for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (s.body[k] >= 0) {
            EXPECT_EQ(s.layer[k], kKinematicLayer) << "kinematic disc " << k << " was relayered";
            continue;
        }
        const int row = p.row[k];
        const int expected = row < 0 ? 0 : row / 2;
        EXPECT_EQ(s.layer[k], expected) << "disc " << k << " (row " << row << ", y = " << s.y[k] << ")";
        EXPECT_EQ(s.layer[k], std::max(0, static_cast<int>(std::floor((s.y[k] - kY0) / kThickness))));
        if (s.layer[k] >= 0 && s.layer[k] < 3) ++per_layer[s.layer[k]];
    }
    EXPECT_EQ(per_layer[0], 2 * kCols + 1);
    EXPECT_EQ(per_layer[1], 2 * kCols);
    EXPECT_EQ(per_layer[2], 2 * kCols);
}

TEST(Bonds, WithinLayerRuleIsExact)
{
    const Pack p = make_pack();
    auto e = make_engine(p, rules(2, 2, 0));
    assign_layers_by_height(*e, kY0, kThickness);
    const int made = e->create_bonds(kTolerance);
    const ById s = by_id(*e);
    const std::set<IdPair> got = bond_set(e->bonds()), want = expected_bonds(s);
    EXPECT_EQ(made, static_cast<int>(got.size()));
    EXPECT_EQ(got, want);
    // and the rule as stated, bond by bond
    for (const auto& [a, b] : got) {
        EXPECT_EQ(s.layer[a], s.layer[b]) << "cross-layer bond " << a << "-" << b;
        EXPECT_EQ(s.material[a], s.material[b]) << "bond across materials " << a << "-" << b;
        EXPECT_FALSE(s.body[a] >= 0 && s.body[b] >= 0) << "bond between two kinematic discs";
    }
    // a few pairs by hand: the shifted disc (row 2, col 2) keeps its overlapping right neighbour
    // and loses its gapped left one
    const std::int64_t shifted = 2 * kCols + 2;
    EXPECT_TRUE(got.count({shifted, shifted + 1})) << "overlapping right neighbour not bonded";
    EXPECT_FALSE(got.count({shifted - 1, shifted})) << "gapped left neighbour bonded";
    // rows 1 and 2 touch but lie in different layers: no bond between them
    for (const auto& [a, b] : got) EXPECT_FALSE(p.row[a] == 1 && p.row[b] == 2) << a << "-" << b;
    // the free disc below y0 (layer 0) bonds to its two row-0 neighbours (ids 2 and 3, x = 4 and 6)
    const std::int64_t below = kRows * kCols;
    EXPECT_TRUE(got.count({2, below}));
    EXPECT_TRUE(got.count({3, below}));
    // row 0, cols 4 and 5 (x = 8 and 10) touch but are of different materials
    EXPECT_FALSE(got.count({4, 5}));
    EXPECT_TRUE(got.count({3, 4}));
    EXPECT_TRUE(got.count({5, 6}));
    // the kinematic discs (layer 0, material 1): bonded to the row-0 discs they touch (ids 5, 6
    // and 6, 7), not to each other
    const std::int64_t k0 = p.kinematic_first, k1 = k0 + 1;
    EXPECT_FALSE(got.count({k0, k1}));
    EXPECT_TRUE(got.count({5, k0}));
    EXPECT_TRUE(got.count({6, k0}));
    EXPECT_TRUE(got.count({6, k1}));
    EXPECT_TRUE(got.count({7, k1}));
    // the same pack with an unrestricted rule (bond = 1) bonds the cross-layer contacts too
    auto all = make_engine(p, rules(1, 1, 0));
    assign_layers_by_height(*all, kY0, kThickness);
    all->create_bonds(kTolerance);
    const std::set<IdPair> got_all = bond_set(all->bonds());
    EXPECT_GT(got_all.size(), got.size());
    EXPECT_TRUE(std::includes(got_all.begin(), got_all.end(), got.begin(), got.end()));
    // calling again adds nothing and keeps the bonds
    EXPECT_EQ(e->create_bonds(kTolerance), 0);
    EXPECT_EQ(bond_set(e->bonds()), want);
}

TEST(Bonds, MinIdSkipsPairsBothBelowIt)
{
    const Pack p = make_pack();
    auto e = make_engine(p, rules(2, 2, 0));
    assign_layers_by_height(*e, kY0, kThickness);
    const ById s = by_id(*e);
    const std::int64_t min_id = 3 * kCols;  // rows 3-5 and the extras are "new"
    const int first = e->create_bonds(kTolerance, min_id);
    const std::set<IdPair> got = bond_set(e->bonds()), want = expected_bonds(s, min_id);
    EXPECT_EQ(got, want);
    EXPECT_EQ(first, static_cast<int>(want.size()));
    for (const auto& [a, b] : got) EXPECT_TRUE(a >= min_id || b >= min_id) << a << "-" << b;
    // some old-old pair was skipped, and some old-new pair was bonded
    const std::set<IdPair> full = expected_bonds(s);
    EXPECT_LT(want.size(), full.size());
    bool old_new = false;
    for (const auto& [a, b] : got) old_new = old_new || (std::min(a, b) < min_id);
    EXPECT_TRUE(old_new);
    // a second call without min_id adds exactly the skipped ones, keeping the rest
    const int second = e->create_bonds(kTolerance);
    EXPECT_EQ(second, static_cast<int>(full.size() - want.size()));
    EXPECT_EQ(bond_set(e->bonds()), full);
}

}  // namespace
}  // namespace stratadem
