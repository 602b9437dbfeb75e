// Test 7: the cell/Verlet neighbour list against an O(N^2) search, for random polydisperse packs,
// static and while the particles move through many rebuilds and reorders.
//
// Built list == brute force: every pair with d < cutoff_scale (r_i + r_j) + skin, as sorted
// (id, id) pairs. Between rebuilds the list must still hold every pair in contact (d < r_i + r_j)
// and every pair within bond range (d < cutoff_scale (r_i + r_j)). The CSR is checked too: rows
// sorted, upper_start right, and each pair seen once with + (row pair_i) and once with - (row pair_j).
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"

#include "core/geometry/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

//! Structural checks of the CSR and the half list; returns an empty string when consistent.
std::string check_csr(const Engine& e)
{
    const NeighbourList& nl = e.neighbours();
    auto row = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.row_offset);
    auto up = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.upper_start);
    auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.neighbour);
    auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.slot_pair);
    auto pi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_i);
    auto pj = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_j);
    if (nl.n != e.state().n) return "list built for another particle count";
    if (nl.nnz != 2 * nl.npairs) return "nnz != 2 npairs";
    if (row(0) != 0 || row(nl.n) != nl.nnz) return "row offsets do not span the entries";
    std::vector<int> plus(nl.npairs, 0), minus(nl.npairs, 0);
    for (int i = 0; i < nl.n; ++i) {
        if (row(i + 1) < row(i)) return "row offsets decrease at " + std::to_string(i);
        for (int k = row(i); k < row(i + 1); ++k) {
            const int j = nb(k);
            if (j < 0 || j >= nl.n || j == i) return "bad partner in row " + std::to_string(i);
            if (k > row(i) && nb(k - 1) >= j) return "row " + std::to_string(i) + " not strictly ascending";
            const bool upper = k >= up(i);
            if (upper != (j > i)) return "upper_start wrong in row " + std::to_string(i);
            const int s = sp(k);
            const int p = slot_pair_index(s);
            if (p < 0 || p >= nl.npairs) return "slot_pair out of range";
            if (slot_pair_sign(s) > 0) {
                if (pi(p) != i || pj(p) != j) return "+ entry does not match its pair " + std::to_string(p);
                ++plus[p];
            } else {
                if (pi(p) != j || pj(p) != i) return "- entry does not match its pair " + std::to_string(p);
                ++minus[p];
            }
        }
    }
    for (int p = 0; p < nl.npairs; ++p) {
        if (pi(p) >= pj(p)) return "pair_i >= pair_j at " + std::to_string(p);
        if (plus[p] != 1 || minus[p] != 1)
            return "pair " + std::to_string(p) + " seen " + std::to_string(plus[p]) + " times with + and " +
                   std::to_string(minus[p]) + " with -";
    }
    return {};
}

//! n discs at uniformly random centres in [x0, x1] x [y0, y1], radii as draw_radius; a disc is redrawn
//! while it overlaps another by more than max_overlap times the smaller radius (O(n^2), test-sized).
std::vector<Disc> random_pack(double x0, double y0, double x1, double y1, double rmin, double rmax, int classes, int n,
                              double max_overlap, Random& rng)
{
    std::vector<Disc> out;
    for (int tries = 0; static_cast<int>(out.size()) < n && tries < 100 * n; ++tries) {
        const double r = draw_radius(rng, rmin, rmax, classes);
        const Disc d{rng.uniform(x0 + r, x1 - r), rng.uniform(y0 + r, y1 - r), r};
        bool ok = true;
        for (const auto& o : out)
            if (std::hypot(o.x - d.x, o.y - d.y) < d.r + o.r - max_overlap * std::min(d.r, o.r)) {
                ok = false;
                break;
            }
        if (ok) out.push_back(d);
    }
    return out;
}

//! Pairs (by id) that are in `want` but missing from the sorted list `have`.
std::vector<IdPair> missing(const std::vector<IdPair>& want, const std::vector<IdPair>& have)
{
    std::vector<IdPair> out;
    std::set_difference(want.begin(), want.end(), have.begin(), have.end(), std::back_inserter(out));
    return out;
}

struct Case {
    const char* name;
    double rmin, rmax;
    int classes;
    double eps_b;  // > 0: a bonding rule, so the list cutoff scale is 1 + eps_b
    double skin;   // 0: engine default (0.2 rmin)
    int count;     // discs
    std::uint64_t seed;
    double width = 24.0, height = 18.0;  // m, the box of the pack
    int steps = 800;                     // steps checked against the brute force
};

void run_case(const Case& c)
{
    SCOPED_TRACE(c.name);
    const double width = c.width, height = c.height;
    Random rng(c.seed);
    const std::vector<Disc> discs = random_pack(0.0, 0.0, width, height, c.rmin, c.rmax, c.classes, c.count, 0.2, rng);
    ASSERT_EQ(static_cast<int>(discs.size()), c.count);
    HostState h = make_particles(discs, {1.0});
    const double vscale = 2.0;  // m/s
    for (int i = 0; i < h.n; ++i) {
        h.v(i, 0) = rng.uniform(-vscale, vscale);
        h.v(i, 1) = rng.uniform(-vscale, vscale);
    }
    double top = 0;
    for (const auto& d : discs) top = std::max(top, d.y + d.r);
    const std::vector<WallSegment> walls = {soft_wall(-2, -1, width + 2, -1), soft_wall(-1, -2, -1, top + 2),
                                            soft_wall(width + 1, -2, width + 1, top + 2),
                                            soft_wall(-2, top + 1, width + 2, top + 1)};
    EngineParams p = quiet_params(1.0e-3);
    p.skin = c.skin;
    p.reorder_every = 3;
    const int bond = c.eps_b > 0 ? 1 : 0;
    Engine e(p, h, one_rule(1.0e4, 0, 0, 0, c.eps_b, bond), 1, walls, {});
    const double scale = e.neighbours().cutoff_scale;
    const double skin = e.neighbours().skin;
    ASSERT_DOUBLE_EQ(scale, 1.0 + (bond ? c.eps_b : 0.0));
    ASSERT_GT(skin, 0.0);

    // the fresh list
    {
        const HostState now = to_host(e.state());
        const auto brute = brute_force_pairs(now, scale, skin);
        ASSERT_GT(2 * brute.size(), static_cast<std::size_t>(h.n)) << "the pack is too sparse to test anything";
        ASSERT_EQ(listed_id_pairs(e), brute);
        ASSERT_EQ(check_csr(e), "");
    }

    int last_rebuild = e.rebuild_count();
    int rebuilds_checked = 0, steps_checked = 0;
    for (int s = 0; s < c.steps; ++s) {
        e.step();
        const HostState now = to_host(e.state());
        const auto listed = listed_id_pairs(e);
        const auto contacts = brute_force_pairs(now, 1.0, 0.0);
        ASSERT_TRUE(missing(contacts, listed).empty())
            << missing(contacts, listed).size() << " touching pairs not listed at step " << e.step_count();
        if (scale > 1.0) {
            const auto in_range = brute_force_pairs(now, scale, 0.0);
            ASSERT_TRUE(missing(in_range, listed).empty())
                << "pairs within bond range not listed at step " << e.step_count();
        }
        ++steps_checked;
        if (e.rebuild_count() != last_rebuild) {
            last_rebuild = e.rebuild_count();
            ASSERT_EQ(listed, brute_force_pairs(now, scale, skin)) << "rebuilt list differs at step " << e.step_count();
            ASSERT_EQ(check_csr(e), "") << "at step " << e.step_count();
            ++rebuilds_checked;
        }
    }
    std::printf("neighbour list %s: %d particles, %d steps, %d rebuilds (cutoff scale %.3f, skin %.3f m)\n", c.name,
                h.n, steps_checked, rebuilds_checked, scale, skin);
    EXPECT_GE(rebuilds_checked, 20) << "too few rebuilds to exercise the list";
}

}  // namespace

TEST(NeighbourList, UniformRadiiStaticAndMoving)
{
    run_case({"uniform 0.5-1.5", 0.5, 1.5, 0, 0.0, 0.0, 100, 11});
}

TEST(NeighbourList, FourSizeClassesWithBondRangeStaticAndMoving)
{
    run_case({"4 classes 0.25-1.0, eps_b 0.08", 0.25, 1.0, 4, 0.08, 0.0, 260, 12});
}

// A strip more than 512 cells wide and 5 tall: long cell rows, the shape of the 1M bench pack.
TEST(NeighbourList, WideStripStaticAndMoving)
{
    Case c{"wide strip, uniform 0.08-0.12", 0.08, 0.12, 0, 0.0, 0.0, 3000, 14};
    c.width = 150.0;
    c.height = 1.2;
    c.steps = 120;
    ASSERT_GT(c.width / (2 * c.rmax + 0.2 * c.rmin), 512.0) << "the strip must be more than 512 cells wide";
    run_case(c);
}

TEST(NeighbourList, LargeSkinStaticAndMoving)
{
    run_case({"uniform 0.4-0.6, skin 0.5", 0.4, 0.6, 0, 0.02, 0.5, 320, 13});
}
