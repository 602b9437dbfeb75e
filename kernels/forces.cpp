#include "kernels/forces.hpp"

#include <type_traits>

namespace stratadem {
namespace {

#ifdef KOKKOS_ENABLE_SERIAL
//! The Serial fast path of gather_forces: one work item owns the whole force array and adds, in this
//! order, m g, every pair force in pair order (+ on pair_i, - on pair_j), then the walls.
void scatter_forces_serial(const VecView& f, const VecView& x, const View1<double>& radius, const View1<double>& mass,
                           const NeighbourList& nl, const VecView& fpair, const View1<WallSegment>& walls, int nwalls,
                           const View1<int>& near_wall, double gx, double gy)
{
    const int n = nl.n, npairs = nl.npairs;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    Kokkos::parallel_for(
        "dem::contact::scatter_serial", Kokkos::RangePolicy<Kokkos::Serial>(0, 1), KOKKOS_LAMBDA(int) {
            for (int i = 0; i < n; ++i) {
                f(i, 0) = mass(i) * gx;
                f(i, 1) = mass(i) * gy;
            }
            for (int p = 0; p < npairs; ++p) {
                const int i = pi(p), j = pj(p);
                const double fx = fpair(p, 0), fy = fpair(p, 1);
                f(i, 0) += fx;
                f(i, 1) += fy;
                f(j, 0) -= fx;
                f(j, 1) -= fy;
            }
            for (int i = 0; i < n; ++i) {
                if (!near_wall(i)) continue;
                double fx = f(i, 0), fy = f(i, 1);
                for (int w = 0; w < nwalls; ++w) walls(w).add_force(x(i, 0), x(i, 1), radius(i), fx, fy);
                f(i, 0) = fx;
                f(i, 1) = fy;
            }
        });
}
#endif

}  // namespace

void gather_forces(const VecView& f, const VecView& x, const View1<double>& radius, const View1<double>& mass,
                   const NeighbourList& nl, const VecView& fpair, const View1<WallSegment>& walls, int nwalls,
                   const View1<int>& near_wall, double gx, double gy, bool portable)
{
#ifdef KOKKOS_ENABLE_SERIAL
    if constexpr (std::is_same_v<ExecSpace, Kokkos::Serial>) {
        if (!portable) {
            scatter_forces_serial(f, x, radius, mass, nl, fpair, walls, nwalls, near_wall, gx, gy);
            return;
        }
    }
#endif
    const auto row = nl.row_offset;
    const auto slot_pair = nl.slot_pair;
    Kokkos::parallel_for(
        "dem::contact::gather", RangePolicy(0, nl.n), KOKKOS_LAMBDA(int i) {
            // gravity
            double fx = mass(i) * gx, fy = mass(i) * gy;
            // pair forces, in the row's fixed order: + when stored as (i, j), - when as (j, i);
            // branch-free, as the sign of neighbouring entries is unpredictable
            for (int k = row(i); k < row(i + 1); ++k) {
                const int sp = slot_pair(k);
                const int p = slot_pair_index(sp);
                const double sign = slot_pair_sign(sp);
                fx += sign * fpair(p, 0);
                fy += sign * fpair(p, 1);
            }
            // walls (only a few particles are near one)
            if (near_wall(i))
                for (int w = 0; w < nwalls; ++w) walls(w).add_force(x(i, 0), x(i, 1), radius(i), fx, fy);
            f(i, 0) = fx;
            f(i, 1) = fy;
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
