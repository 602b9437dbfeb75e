#pragma once
//! \file particles.hpp  Turning host-side disc lists into particle state, and relabelling it.
#include "core/geometry/packing.hpp"
#include "kernels/state.hpp"

#include <vector>

namespace stratadem {

//! Host state for discs: id = index, mass = density[material] * pi * r^2 (1 m thick), at rest,
//! free (body -1), layer 0, package 0. material: one entry per disc, or empty for all 0.
HostState make_particles(const std::vector<Disc>& discs, const std::vector<double>& density_of_material,
                         const std::vector<int>& material = {});

//! Layer of each free particle: floor((y - y0) / thickness), at least 0.
void layers_by_height(State& s, double y0, double thickness);

//! Free particles of layer top or above join layer top - 1. Returns how many moved.
int merge_layers_from(State& s, int top);

//! Discs (centre, radius) of a state, in slot order.
std::vector<Disc> discs_of(const HostState& h);

}  // namespace stratadem
