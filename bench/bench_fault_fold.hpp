#pragma once
//! \file bench_fault_fold.hpp  FaultFold/<resolution>: the fault stage of the real flexural-slip run
//! (experiments/fault_fold/flexural_slip_weak_growth.toml, weak growth, calibrated cover) from its
//! cached state at a few metres of slip (bench/fault_fold_state.hpp): the hanging wall moving at the
//! scene's slip rate, the scene's own time step, bonds, walls and kinematic basement. Growth deposition,
//! snapshots and checkpoints are not in it (docs/performance.md counts them from a whole run's log).
#include <string>

namespace stratadem::bench {

//! Registers FaultFold/coarse, FaultFold/medium and FaultFold/paper.
void register_fault_fold_benchmarks();

//! --stratadem_profile for the FaultFold cases selected by `filter` (case_selected, bench_models.hpp).
void profile_fault_fold(const std::string& filter, long steps);

}  // namespace stratadem::bench
