#include "kernels/energy_budget.hpp"

#include "kernels/diagnostics.hpp"

namespace stratadem {

EnergyBudget energy_budget(const Engine& e, const std::vector<PairRule>& rules, int nmat)
{
    const State& s = e.state();
    EnergyBudget b;
    b.kinetic = kinetic_energy(s);

    View1<PairRule> rv("dem::energy::rules", rules.size());
    auto hr = Kokkos::create_mirror_view(rv);
    for (std::size_t k = 0; k < rules.size(); ++k) hr(k) = rules[k];
    Kokkos::deep_copy(rv, hr);
    const NeighbourList& nl = e.neighbours();
    const auto x = s.x;
    const auto mat = s.material;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    const auto fp = e.pair_forces();
    const int npairs = fp.extent_int(0) < nl.npairs ? fp.extent_int(0) : nl.npairs;
    b.pair_elastic = deterministic_sum(
        "dem::energy::pairs", npairs, KOKKOS_LAMBDA(int p) {
            const int i = pi(p), j = pj(p);
            const PairRule r = rv(mat(i) * nmat + mat(j));
            const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
            const double d = dem_sqrt(dx * dx + dy * dy);
            if (!(d > 0.0)) return 0.0;
            const double nx = dx / d, ny = dy / d;
            const double fn = fp(p, 0) * nx + fp(p, 1) * ny;  // along the line of centres
            const double ft = fp(p, 1) * nx - fp(p, 0) * ny;  // across it
            return 0.5 * fn * fn / r.kn + (r.ks > 0.0 ? 0.5 * ft * ft / r.ks : 0.0);
        });

    const auto walls = e.wall_view();
    const int nwalls = static_cast<int>(e.walls().size());
    const auto rad = s.radius;
    b.wall_elastic = deterministic_sum(
        "dem::energy::walls", s.n, KOKKOS_LAMBDA(int i) {
            double u = 0.0;
            for (int w = 0; w < nwalls; ++w) {
                double fx = 0.0, fy = 0.0;
                walls(w).add_force(x(i, 0), x(i, 1), rad(i), fx, fy);
                u += walls(w).kn > 0.0 ? 0.5 * (fx * fx + fy * fy) / walls(w).kn : 0.0;
            }
            return u;
        });

    const auto m = s.mass;
    const auto body = s.body;
    const double gx = e.params().gx, gy = e.params().gy;
    b.gravity = deterministic_sum(
        "dem::energy::gravity", s.n,
        KOKKOS_LAMBDA(int i) { return body(i) >= 0 ? 0.0 : -m(i) * (gx * x(i, 0) + gy * x(i, 1)); });
    return b;
}

}  // namespace stratadem
