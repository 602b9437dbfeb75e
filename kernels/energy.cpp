#include "kernels/energy.hpp"

#include "kernels/diagnostics.hpp"

namespace stratadem {

double pair_elastic_energy(const State& s, const NeighbourList& nl, const VecView& pair_force, double kn, double ks)
{
    const auto x = s.x;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    const auto f = pair_force;
    const double inv_kn = 1.0 / kn, inv_ks = ks > 0 ? 1.0 / ks : 0.0;
    return deterministic_sum(
        "dem::diag::elastic_energy", nl.npairs, KOKKOS_LAMBDA(int p) {
            const int i = pi(p), j = pj(p);
            const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
            const double r = dem_sqrt(dx * dx + dy * dy);
            if (!(r > 0.0)) return 0.0;
            const double nx = dx / r, ny = dy / r;
            const double fn = f(p, 0) * nx + f(p, 1) * ny;  // normal and tangential parts of the pair force
            const double ft = -f(p, 0) * ny + f(p, 1) * nx;
            return 0.5 * (fn * fn * inv_kn + ft * ft * inv_ks);
        });
}

}  // namespace stratadem
