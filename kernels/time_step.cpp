#include "kernels/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stratadem {

int max_coordination(const State& s, const NeighbourList& nl, const View1<int>& pair_bond, const View1<int>& bond_broken,
                     const View1<WallSegment>& walls, int nwalls)
{
    const auto x = s.x;
    const auto r = s.radius;
    const auto row = nl.row_offset;
    const auto nb = nl.neighbour;
    const auto slot_pair = nl.slot_pair;
    const bool bonded = pair_bond.data() != nullptr;
    int zmax = 0;
    Kokkos::parallel_reduce(
        "dem::dt::coordination", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& m) {
            int z = 0;
            for (int k = row(i); k < row(i + 1); ++k) {
                const int j = nb(k);
                const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
                const double R = r(i) + r(j);
                bool active = dx * dx + dy * dy < R * R;
                if (bonded && !active) {
                    const int sp = slot_pair(k);
                    const int b = pair_bond(slot_pair_index(sp));
                    active = b >= 0 && !bond_broken(b);
                }
                z += active ? 1 : 0;
            }
            for (int w = 0; w < nwalls; ++w) {
                double fx = 0, fy = 0;
                walls(w).add_force(x(i, 0), x(i, 1), r(i), fx, fy);
                z += (fx != 0 || fy != 0) ? 1 : 0;
            }
            m = z > m ? z : m;
        },
        Kokkos::Max<int>(zmax));
    return zmax;
}

CriticalStep critical_step(const State& s, int measured, int min_coordination, const std::vector<PairRule>& rules,
                           const std::vector<WallSegment>& walls)
{
    CriticalStep c;
    for (const auto& r : rules) c.k_max = std::max(c.k_max, r.kn + r.ks);
    for (const auto& w : walls) c.k_max = std::max(c.k_max, w.kn);
    const auto m = s.mass;
    const auto body = s.body;
    double m_min = std::numeric_limits<double>::max();
    Kokkos::parallel_reduce(
        "dem::dt::m_min", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, double& v) {
            if (body(i) < 0 && m(i) < v) v = m(i);
        },
        Kokkos::Min<double>(m_min));
    c.m_min = m_min;
    c.measured = measured;
    c.coordination = std::max({measured, min_coordination, 1});
    c.dt = 2.0 / std::sqrt(2.0 * c.coordination * c.k_max / c.m_min);
    return c;
}

} // namespace stratadem
