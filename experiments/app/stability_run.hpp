#pragma once
//! \file stability_run.hpp  Runs one case of the stability study in this process (the child side of
//! `stratadem study stability`): reads and builds its scene, runs it, and measures energy, bonds,
//! speeds, the dt onset or the offset error. What the case provokes (a refusal, the guard) is part of
//! the result, never an exception.
#include "core/scene_spec.hpp"
#include "experiments/app/stability_cases.hpp"

#include <string>

namespace stratadem {

//! `scenes_dir`: the folder of the case scenes; `case_dir`: a folder for this case's files (run
//! directories, captured messages), created if missing.
CaseResult run_stability_case(const StabilityCase& c, const std::string& scenes_dir, const std::string& case_dir);

//! The dt onset of a scene: the largest factor of the critical-step estimate found stable and the
//! smallest found unstable (energy up 1000-fold, non-finite, or the guard) in runs of `steps` steps
//! with no damping assumed by the criterion. Bisection from [lo, hi] to `resolution`.
struct OnsetScan {
    double stable = 0, unstable = 0;  //!< dt / estimate
    double estimate = 0;              //!< s
    int trials = 0;
};
OnsetScan scan_onset(const SceneSpec& spec, long steps, double lo = 0.5, double hi = 2.0, double resolution = 5e-4);

//! One trial of the scan: true when `steps` steps at dt = factor x estimate stay bounded.
bool bounded_at(const SceneSpec& spec, double factor, long steps);

} // namespace stratadem
