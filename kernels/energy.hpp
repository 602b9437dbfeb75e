#pragma once
//! \file energy.hpp  Elastic energy stored in the pair springs (per metre of thickness), from the pair
//! forces of the last evaluation: U = sum fn^2 / (2 kn) + ft^2 / (2 ks) over listed pairs.
#include "kernels/neighbour_list.hpp"

namespace stratadem {

//! kn, ks (N/m) of the one material of the pairs (ks = 0: tangential part ignored). Fixed-order sum.
double pair_elastic_energy(const State& s, const NeighbourList& nl, const VecView& pair_force, double kn, double ks);

}  // namespace stratadem
