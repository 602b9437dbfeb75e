#pragma once
//! \file fault_fold_state.hpp  The state at the start of the fault stage of a real fault-fold run
//! (experiments/fault_fold/flexural_slip_weak_growth.toml at one resolution), for the FaultFold
//! benchmarks: made once by running the scene to a few metres of slip into a cached run directory
//! (deposition, pregrowth settle, bonding, the first steps of faulting, a restart checkpoint), then
//! restored from that checkpoint, exactly as `stratadem run --resume` does.
#include "experiments/scenes/scene_builder.hpp"

#include <string>

namespace stratadem::bench {

//! The scene file the FaultFold benchmarks run (in the source tree).
std::string fault_fold_scene_file();

//! Scene restored from the newest checkpoint of `cache_dir/fault_fold_<resolution>`; the run is made
//! there first if it is missing or unfinished (at paper resolution that takes about half an hour on
//! one core). Throws std::runtime_error naming the directory when it cannot be made or read.
Scene fault_fold_state(const std::string& resolution, const std::string& cache_dir);

}  // namespace stratadem::bench
