//! \file onlap.cpp  The hanging-wall end of a growth horizon (see onlap.hpp).
#include "repro/onlap.hpp"

#include <cmath>

namespace stratadem {

double onlap_distance_m(const HorizonRecord& horizon, double fault_x_m)
{
    if (!horizon.profile || !std::isfinite(fault_x_m)) return metrics_nan;
    const HorizonProfile& p = *horizon.profile;
    const int n = static_cast<int>(p.z_m.size());
    const auto valid = [&](int i) { return std::isfinite(p.z_m[i]); };
    const auto x_of = [&](int i) { return p.x0_m + i * p.dx_m; };
    int end = n - 1;
    while (end >= 0 && !valid(end)) --end;
    if (end < 0 || x_of(n - 1) - x_of(end) > kOnlapFarFieldM) return metrics_nan;
    int reached = end;
    for (int i = end - 1; i >= 0 && reached - i <= kOnlapMaxGapBins + 1; --i)
        if (valid(i)) reached = i;
    return x_of(reached) - fault_x_m;
}

}  // namespace stratadem
