#include "kernels/particles.hpp"

#include <cmath>

namespace stratadem {

HostState make_particles(const std::vector<Disc>& discs, const std::vector<double>& density,
                         const std::vector<int>& material)
{
    State dev;
    dev.resize(static_cast<int>(discs.size()));
    HostState h = to_host(dev);
    for (int i = 0; i < h.n; ++i) {
        const int m = material.empty() ? 0 : material[i];
        h.x(i, 0) = discs[i].x;
        h.x(i, 1) = discs[i].y;
        h.v(i, 0) = h.v(i, 1) = 0.0;
        h.f(i, 0) = h.f(i, 1) = 0.0;
        h.radius(i) = discs[i].r;
        h.mass(i) = density.at(m) * M_PI * discs[i].r * discs[i].r;
        h.inv_mass(i) = 1.0 / h.mass(i);
        h.material(i) = m;
        h.layer(i) = 0;
        h.package(i) = 0;
        h.body(i) = -1;
        h.id(i) = i;
    }
    return h;
}

std::vector<Disc> discs_of(const HostState& h)
{
    std::vector<Disc> d(h.n);
    for (int i = 0; i < h.n; ++i) d[i] = {h.x(i, 0), h.x(i, 1), h.radius(i)};
    return d;
}

void layers_by_height(State& s, double y0, double thickness)
{
    const auto x = s.x;
    const auto layer = s.layer;
    const auto body = s.body;
    Kokkos::parallel_for(
        "dem::layers::by_height", RangePolicy(0, s.n), KOKKOS_LAMBDA(int i) {
            if (body(i) >= 0) return;
            const double l = (x(i, 1) - y0) / thickness;
            layer(i) = l < 0 ? 0 : static_cast<int>(l);
        });
}

int merge_layers_from(State& s, int top)
{
    const auto layer = s.layer;
    const auto body = s.body;
    int moved = 0;
    Kokkos::parallel_reduce(
        "dem::layers::merge_from", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& c) {
            if (body(i) >= 0 || layer(i) < top) return;
            layer(i) = top - 1;
            ++c;
        },
        moved);
    return moved;
}

}  // namespace stratadem
