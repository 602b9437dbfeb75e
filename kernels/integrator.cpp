#include "kernels/integrator.hpp"

namespace stratadem {

double kick_drift(const State& s, const VecView& body_velocity, double dt, double alpha, const VecView& x_ref)
{
    const auto x = s.x, v = s.v, f = s.f;
    const auto inv_m = s.inv_mass;
    const auto body = s.body;
    const double h = 0.5 * dt;
    double max_d2 = 0;
    Kokkos::parallel_reduce(
        "dem::integrate::kick_drift", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, double& m) {
            const int b = body(i);
            if (b < 0) {
                v(i, 0) += h * (f(i, 0) * inv_m(i) - alpha * v(i, 0));
                v(i, 1) += h * (f(i, 1) * inv_m(i) - alpha * v(i, 1));
            } else {
                v(i, 0) = body_velocity(b, 0);
                v(i, 1) = body_velocity(b, 1);
            }
            x(i, 0) += v(i, 0) * dt;
            x(i, 1) += v(i, 1) * dt;
            const double dx = x(i, 0) - x_ref(i, 0), dy = x(i, 1) - x_ref(i, 1);
            const double d2 = dx * dx + dy * dy;
            m = d2 > m ? d2 : m;  // max is exact: independent of the reduction order
        },
        Kokkos::Max<double>(max_d2));
    return max_d2;
}

void kick(const State& s, double dt, double alpha)
{
    const auto v = s.v, f = s.f;
    const auto inv_m = s.inv_mass;
    const auto body = s.body;
    const double h = 0.5 * dt;
    const double implicit = 1.0 / (1.0 + alpha * h);
    Kokkos::parallel_for(
        "dem::integrate::kick", RangePolicy(0, s.n), KOKKOS_LAMBDA(int i) {
            if (body(i) >= 0) return;
            v(i, 0) = (v(i, 0) + h * f(i, 0) * inv_m(i)) * implicit;
            v(i, 1) = (v(i, 1) + h * f(i, 1) * inv_m(i)) * implicit;
        });
}

}  // namespace stratadem
