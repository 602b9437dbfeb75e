#pragma once
//! \file deposition.hpp  Growth-strata deposition (SCIENCE.md §2, the paper's heuristic): discs of
//! random radius are placed one at a time at the lowest free spot where they rest on the deposit
//! (touching two discs, or a disc and a side wall, between its supports), until no disc fits below
//! sea level. Host-side geometry; deterministic for a seed.
#include "core/geometry/packing.hpp"

#include <functional>
#include <vector>

namespace stratadem {

struct DepositionLimits {
    double x_left = 0, x_right = 0;   //!< side walls, m (discs stay inside)
    double sea_level = 0;             //!< m: every placed disc has y + r <= sea_level
    double overlap_tolerance = 1e-9;  //!< m: a candidate closer than r_i + r_j - tolerance is rejected
};

//! Places discs on top of `existing` until the accommodation below sea level is full. The radii come
//! from the classes `sizes` (m); `next_class` draws the class of the next disc. When a drawn disc
//! fits nowhere, the smallest class is tried before giving up. Returns the new discs in order.
std::vector<Disc> deposit(const std::vector<Disc>& existing, const DepositionLimits& limits,
                          const std::vector<double>& sizes, const std::function<std::size_t()>& next_class,
                          std::size_t max_discs = 10000000);

}  // namespace stratadem
