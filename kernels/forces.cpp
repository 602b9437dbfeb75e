#include "kernels/forces.hpp"

namespace stratadem {

void gather_forces(const ForceSumData& s, const NeighbourList& nl, const VecView& fpair)
{
    const auto row = nl.row_offset;
    const auto slot_pair = nl.slot_pair;
    const auto f = s.f;
    Kokkos::parallel_for(
        "dem::contact::gather", RangePolicy(0, nl.n), KOKKOS_LAMBDA(int i) {
            double fx, fy;
            s.gravity(i, fx, fy);
            // pair forces, in the row's fixed order: + when stored as (i, j), - when as (j, i);
            // branch-free, as the sign of neighbouring entries is unpredictable
            for (int k = row(i); k < row(i + 1); ++k) {
                const int sp = slot_pair(k);
                const int p = slot_pair_index(sp);
                const double sign = slot_pair_sign(sp);
                fx += sign * fpair(p, 0);
                fy += sign * fpair(p, 1);
            }
            s.add_walls(i, fx, fy);
            f(i, 0) = fx;
            f(i, 1) = fy;
        });
}

#ifdef KOKKOS_ENABLE_SERIAL
void scatter_forces_serial(const ForceSumData& s, const NeighbourList& nl, const VecView& fpair)
{
    const int n = nl.n, npairs = nl.npairs;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    const auto f = s.f;
    Kokkos::parallel_for(
        "dem::contact::scatter_serial", Kokkos::RangePolicy<Kokkos::Serial>(0, 1), KOKKOS_LAMBDA(int) {
            for (int i = 0; i < n; ++i) s.gravity(i, f(i, 0), f(i, 1));
            for (int p = 0; p < npairs; ++p) {
                const int i = pi(p), j = pj(p);
                const double fx = fpair(p, 0), fy = fpair(p, 1);
                f(i, 0) += fx;
                f(i, 1) += fy;
                f(j, 0) -= fx;
                f(j, 1) -= fy;
            }
            for (int i = 0; i < n; ++i) s.add_walls(i, f(i, 0), f(i, 1));
        });
}
#endif

void block_rules(const State& s, const NeighbourList& nl, int nmat, bool per_pair, const View1<int>& block_rule)
{
    const int npairs = nl.npairs;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    const auto material = s.material;
    Kokkos::parallel_for(
        "dem::contact::block_rules", RangePolicy(0, pair_blocks(npairs)), KOKKOS_LAMBDA(int b) {
            const int begin = b * pair_block;
            const int end = pair_block_end(b, npairs);
            const int first = pair_rule_index(material, nmat, pi(begin), pj(begin));
            bool shared = !per_pair;
            for (int p = begin + 1; p < end && shared; ++p)
                shared = pair_rule_index(material, nmat, pi(p), pj(p)) == first;
            block_rule(b) = shared ? first : -1;
        });
}

void flag_near_walls(const State& s, const View1<WallSegment>& walls, int nwalls, double reach, const View1<int>& near)
{
    const auto x = s.x;
    const auto r = s.radius;
    Kokkos::parallel_for(
        "dem::contact::near_walls", RangePolicy(0, s.n), KOKKOS_LAMBDA(int i) {
            int flag = 0;
            for (int w = 0; w < nwalls; ++w) {
                WallSegment probe = walls(w);
                probe.kn = 1.0;  // any force at all means: within r + reach
                double fx = 0, fy = 0;
                probe.add_force(x(i, 0), x(i, 1), r(i) + reach, fx, fy);
                flag |= (fx != 0.0 || fy != 0.0) ? 1 : 0;
            }
            near(i) = flag;
        });
}

}  // namespace stratadem
