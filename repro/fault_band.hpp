#pragma once
//! \file fault_band.hpp  A band of points grown from the basement fault: the shared step of the strain tip
//! and the broken-bond band (docs/metrics.md, "Breaching and the fault tip").
#include "repro/horizons.hpp"

#include <vector>

namespace stratadem {

//! Links the points `members` (indices into x, y) when closer than `link`, and returns, per member in
//! order, whether its component has a point within `near` of the basement fault face between the tip
//! and the hanging-wall cut-off (FaultTrace: tip_x, dip_deg, slip).
std::vector<char> fault_band(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<int>& members, double link, double near, const FaultTrace& fault);

}  // namespace stratadem
