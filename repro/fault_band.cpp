//! \file fault_band.cpp  Components of linked points seeded at the basement fault (see fault_band.hpp).
#include "repro/fault_band.hpp"

#include <algorithm>
#include <cmath>

namespace stratadem {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<char> fault_band(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<int>& members, double link, double near, const FaultTrace& fault)
{
    // contact_labels links d < (1 + tol)(r_a + r_b): radii of half the link distance, tol 0
    const std::vector<double> half(x.size(), 0.5 * link);
    const std::vector<int> labels = contact_labels(x, y, half, members, 0.0);
    const double rad = fault.dip_deg * kPi / 180.0;
    const double c = std::cos(rad), sn = std::sin(rad);
    const double len = std::max(fault.slip, 0.0);
    std::vector<char> seeded(members.size() + 1, 0);
    for (std::size_t k = 0; k < members.size(); ++k) {
        const int a = members[k];
        const double px = x[a] - fault.tip_x, py = y[a];
        const double along = std::clamp(px * c - py * sn, 0.0, len);
        const double dx = px - along * c, dy = py + along * sn;
        if (dx * dx + dy * dy <= near * near) seeded[labels[k]] = 1;
    }
    std::vector<char> in_band(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) in_band[k] = seeded[labels[k]];
    return in_band;
}

}  // namespace stratadem
