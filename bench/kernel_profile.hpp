#pragma once
//! \file kernel_profile.hpp  `--stratadem_profile`: wall time of every Kokkos kernel (and profiling
//! region) over some engine steps, through the Kokkos Tools callbacks, printed in ns per element-step.
#include "kernels/engine.hpp"

#include <string>

namespace stratadem::bench {

//! Runs `steps` steps of `engine` with every kernel timed and prints one table headed `label`;
//! `elements` is the count the per-element figures divide by.
void profile_steps(Engine& engine, const std::string& label, long elements, long steps);

}  // namespace stratadem::bench
