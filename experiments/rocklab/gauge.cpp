//! \file gauge.cpp  The extensometer of a rock test (see gauge.hpp).
#include "experiments/rocklab/gauge.hpp"

#include "kernels/diagnostics.hpp"

#include <algorithm>

namespace stratadem {

GaugeParticles::GaugeParticles(const State& s, double fraction)
{
    const HostState h = to_host(s);
    double y0 = 1e300, y1 = -1e300;
    std::int64_t id_max = 0;  // over every particle: the kernel reads the group of each one's id
    for (int i = 0; i < h.n; ++i) {
        id_max = std::max(id_max, h.id(i));
        if (h.body(i) >= 0) continue;
        y0 = std::min(y0, h.x(i, 1));
        y1 = std::max(y1, h.x(i, 1));
    }
    group_ = View1<int>("dem::lab::gauge_group", id_max + 1);
    auto g = Kokkos::create_mirror_view(group_);
    for (std::int64_t k = 0; k <= id_max; ++k) g(k) = 0;
    for (int i = 0; i < h.n; ++i) {
        if (h.body(i) >= 0) continue;
        if (h.x(i, 1) <= y0 + fraction * (y1 - y0)) g(h.id(i)) = -1, ++n_bottom_;
        if (h.x(i, 1) >= y1 - fraction * (y1 - y0)) g(h.id(i)) = 1, ++n_top_;
    }
    Kokkos::deep_copy(group_, g);
}

double GaugeParticles::length(const State& s) const
{
    const double top = group_height_sum(s, group_, 1);
    const double bottom = group_height_sum(s, group_, -1);
    return top / std::max(1, n_top_) - bottom / std::max(1, n_bottom_);
}

}  // namespace stratadem
