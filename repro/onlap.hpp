#pragma once
//! \file onlap.hpp  Where a growth horizon ends on the hanging-wall side (docs/metrics.md, "Onlap"): an early
//! growth horizon that onlaps the monocline ends in the hanging wall short of the fault, a later one runs up
//! to the fault or across it.
#include "repro/metrics_file.hpp"

namespace stratadem {

//! Empty bins a horizon's hanging-wall piece may bridge (fewer than 2 elements of the layer in a bin: a patchy
//! layer, not its end).
inline constexpr int kOnlapMaxGapBins = 2;
//! The hanging-wall piece must reach this close to the section's hanging-wall end, m.
inline constexpr double kOnlapFarFieldM = 1000.0;

//! The distance, m, from `fault_x_m` to the footwall-most bin of the horizon's hanging-wall piece: the valid
//! bins of its profile (z) reached from its hanging-wall-most valid bin walking towards the footwall across
//! gaps of at most kOnlapMaxGapBins empty bins. Positive: the horizon ends that far into the hanging wall,
//! short of the fault (onlap); about 0 or negative: it reaches the fault, or runs across it onto the footwall.
//! NaN without a profile, without a valid bin within kOnlapFarFieldM of the section's hanging-wall end (the
//! horizon is not a hanging-wall horizon), or with a non-finite `fault_x_m`. The hanging wall is at +x.
double onlap_distance_m(const HorizonRecord& horizon, double fault_x_m);

}  // namespace stratadem
