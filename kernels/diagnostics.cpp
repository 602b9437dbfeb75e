#include "kernels/diagnostics.hpp"

#include <climits>

namespace stratadem {

namespace detail {
View1<double> sum_blocks(int nblocks)
{
    static View1<double> blocks;
    static bool hooked = false;
    if (!hooked) {
        Kokkos::push_finalize_hook([] {  // free it before Kokkos goes (once per initialize)
            blocks = View1<double>();
            hooked = false;
        });
        hooked = true;
    }
    if (static_cast<int>(blocks.extent(0)) < nblocks) blocks = View1<double>("dem::diag::sum_blocks", nblocks);
    return blocks;
}
}  // namespace detail

double kinetic_energy(const State& s)
{
    const auto v = s.v;
    const auto m = s.mass;
    const auto body = s.body;
    return deterministic_sum(
        "dem::diag::ke", s.n,
        KOKKOS_LAMBDA(int i) { return body(i) >= 0 ? 0.0 : 0.5 * m(i) * (v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1)); });
}

FastestParticle fastest_particle(const State& s)
{
    const auto v = s.v;
    const auto body = s.body;
    ValueSlot best;
    Kokkos::parallel_reduce(
        "dem::diag::fastest", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, ValueSlot& m) {
            const double v2 = body(i) >= 0 ? 0.0 : v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1);
            if (MaxLowestSlot::better(v2, i, m.val, m.loc)) {
                m.val = v2;
                m.loc = i;
            }
        },
        MaxLowestSlot(best));
    return {std::sqrt(best.val > 0 ? best.val : 0.0), best.loc};
}

int first_non_finite(const State& s)
{
    const auto x = s.x, v = s.v, f = s.f;
    int first = INT_MAX;
    Kokkos::parallel_reduce(
        "dem::diag::non_finite", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& m) {
            const double sum = x(i, 0) + x(i, 1) + v(i, 0) + v(i, 1) + f(i, 0) + f(i, 1);
            if (!(sum - sum == 0.0) && i < m) m = i;  // NaN or Inf make sum - sum NaN
        },
        Kokkos::Min<int>(first));
    return first == INT_MAX ? -1 : first;
}

void body_reaction(const State& s, int b, double& fx, double& fy)
{
    const auto f = s.f;
    const auto body = s.body;
    fx = deterministic_sum(
        "dem::diag::body_fx", s.n, KOKKOS_LAMBDA(int i) { return body(i) == b ? f(i, 0) : 0.0; });
    fy = deterministic_sum(
        "dem::diag::body_fy", s.n, KOKKOS_LAMBDA(int i) { return body(i) == b ? f(i, 1) : 0.0; });
}

void wall_reaction(const State& s, const View1<WallSegment>& walls, int w, double& fx, double& fy)
{
    const auto x = s.x;
    const auto r = s.radius;
    auto wall_fx = KOKKOS_LAMBDA(int i)
    {
        double a = 0, c = 0;
        walls(w).add_force(x(i, 0), x(i, 1), r(i), a, c);
        return -a;
    };
    auto wall_fy = KOKKOS_LAMBDA(int i)
    {
        double a = 0, c = 0;
        walls(w).add_force(x(i, 0), x(i, 1), r(i), a, c);
        return -c;
    };
    fx = deterministic_sum("dem::diag::wall_fx", s.n, wall_fx);
    fy = deterministic_sum("dem::diag::wall_fy", s.n, wall_fy);
}

int count_free(const State& s)
{
    const auto body = s.body;
    int n = 0;
    Kokkos::parallel_reduce(
        "dem::diag::count_free", RangePolicy(0, s.n), KOKKOS_LAMBDA(int i, int& c) { c += body(i) < 0 ? 1 : 0; }, n);
    return n;
}

int count_faster(const State& s, double speed)
{
    const auto v = s.v;
    const auto body = s.body;
    int n = 0;
    Kokkos::parallel_reduce(
        "dem::diag::count_faster", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& c) {
            c += body(i) < 0 && v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) >= speed * speed ? 1 : 0;
        },
        n);
    return n;
}

std::int64_t id_limit(const State& s)
{
    const auto id = s.id;
    std::int64_t m = -1;
    Kokkos::parallel_reduce(
        "dem::id_limit", RangePolicy(0, s.n), KOKKOS_LAMBDA(int i, std::int64_t& v) { v = id(i) > v ? id(i) : v; },
        Kokkos::Max<std::int64_t>(m));
    return m + 1;
}

double group_height_sum(const State& s, const View1<int>& group_of_id, int group)
{
    const auto x = s.x;
    const auto id = s.id;
    const auto g = group_of_id;
    const std::int64_t nid = static_cast<std::int64_t>(g.extent(0));
    return deterministic_sum(
        "dem::diag::group_height", s.n, KOKKOS_LAMBDA(int i) {
            const std::int64_t k = id(i);
            return k >= 0 && k < nid && g(k) == group ? x(i, 1) : 0.0;
        });
}

}  // namespace stratadem
