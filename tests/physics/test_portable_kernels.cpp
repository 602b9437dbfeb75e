// Issue 14 item 7: the pieces that make the kernels backend-independent. The max-with-slot reducer
// picks the lowest slot of equal values whichever way its join is called; deterministic_sum gives the
// blocked sum as its buffer grows and shrinks; a list built with a reused workspace is the list built
// with fresh arrays, and the list before it stays intact through the next build.
#include "core/geometry/packing.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/neighbour_list.hpp"
#include "kernels/particles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace stratadem;

namespace {

template <class V> std::vector<typename V::non_const_value_type> flat(const V& v)
{
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return {h.data(), h.data() + h.span()};
}

State pack_state(int nx, double shift)
{
    std::vector<Disc> discs;
    for (int k = 0; k < nx * nx; ++k) discs.push_back({(k % nx) * 1.9 + shift * (k % 3), (k / nx) * 1.9, 1.0});
    State s;
    from_host(make_particles(discs, {1.0}), s);
    return s;
}

double sum_of(const View1<double>& v)
{
    return deterministic_sum(
        "test::sum", static_cast<int>(v.extent(0)), KOKKOS_LAMBDA(int i) { return v(i); });
}

}  // namespace

TEST(PortableKernels, MaxLowestSlotJoinKeepsTheLowestSlotOfATie)
{
    ValueSlot a{2.0, 7}, b{2.0, 3}, c{1.0, 0};
    ValueSlot r;
    MaxLowestSlot red(r);
    ValueSlot x = a;
    red.join(x, b);
    EXPECT_EQ(x.loc, 3);
    x = b;
    red.join(x, a);
    EXPECT_EQ(x.loc, 3);
    red.join(x, c);
    EXPECT_EQ(x.loc, 3);

    // every free particle equally fast: the lowest slot, not whichever thread joined last
    State s = pack_state(40, 0.0);
    Kokkos::deep_copy(s.v, 1.5);
    const FastestParticle f = fastest_particle(s);
    EXPECT_EQ(f.slot, 0);
    EXPECT_DOUBLE_EQ(f.speed, std::sqrt(2 * 1.5 * 1.5));
}

TEST(PortableKernels, DeterministicSumMatchesTheBlockedSumAtEverySize)
{
    for (int n : {0, 1, 255, 256, 257, 5000, 300, 70000, 10}) {
        View1<double> v("v", n);
        auto h = Kokkos::create_mirror_view(v);
        for (int i = 0; i < n; ++i) h(i) = 1.0 / (1.0 + i) * (i % 2 ? -1.0 : 1.0) + 1e-3 * i;
        Kokkos::deep_copy(v, h);
        double expect = 0.0;
        for (int b = 0; b * 256 < n; ++b) {
            double s = 0.0;
            for (int i = b * 256; i < n && i < (b + 1) * 256; ++i) s += h(i);
            expect += s;
        }
        EXPECT_EQ(sum_of(v), expect) << "n = " << n;
    }
}

TEST(PortableKernels, ReusedWorkspaceGivesTheFreshList)
{
    NeighbourWorkspace ws;
    NeighbourList prev, nl;
    std::vector<int> prev_pairs;
    // sizes up and down, so the arrays are grown and then used in part
    for (int nx : {20, 30, 12, 30, 25}) {
        const State s = pack_state(nx, 0.05 * nx);
        NeighbourList fresh;
        build_neighbour_list(s, 0.3, 1.0, fresh);
        prev = nl;
        prev_pairs = prev.npairs > 0 ? flat(prev.pair_j) : std::vector<int>{};
        build_neighbour_list(s, 0.3, 1.0, nl, ws);
        ASSERT_EQ(nl.npairs, fresh.npairs);
        ASSERT_EQ(nl.nnz, fresh.nnz);
        EXPECT_EQ(flat(nl.row_offset), flat(fresh.row_offset));
        EXPECT_EQ(flat(nl.upper_start), flat(fresh.upper_start));
        EXPECT_EQ(flat(nl.neighbour), flat(fresh.neighbour));
        EXPECT_EQ(flat(nl.slot_pair), flat(fresh.slot_pair));
        EXPECT_EQ(flat(nl.pair_i), flat(fresh.pair_i));
        EXPECT_EQ(flat(nl.pair_j), flat(fresh.pair_j));
        EXPECT_EQ(flat(nl.x_at_build), flat(s.x));
        EXPECT_EQ(static_cast<int>(nl.pair_j.extent(0)), nl.npairs);
        if (prev.npairs > 0) {
            EXPECT_EQ(flat(prev.pair_j), prev_pairs) << "the previous list was overwritten";
        }
    }
}
