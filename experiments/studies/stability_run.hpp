#pragma once
//! \file stability_run.hpp  Runs one case of the stability study in this process (the child side of
//! `stratadem study stability`): reads and builds its scene, runs it, and measures energy, bonds,
//! speeds, the dt onset or the offset error. What the case provokes (a refusal, the guard) is part of
//! the result, never an exception.
#include "core/io/checkpoint_io.hpp"
#include "core/spec/scene_spec.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "experiments/studies/stability_cases.hpp"

#include <string>

namespace stratadem {

//! `scenes_dir`: the folder of the case scenes; `case_dir`: a folder for this case's files (run
//! directories, captured messages), created if missing.
CaseResult run_stability_case(const StabilityCase& c, const std::string& scenes_dir, const std::string& case_dir);

//! The state every trial of a scan starts from: the scene as built (generic scenes), or for a
//! fault-fold scene built, settled (bodies paused, fault_fold.settle_time or until
//! fault_fold.settle_max_speed) and bonded as a fault-fold run is before faulting (the top-sliver
//! merge left out), kept as an engine checkpoint so that every trial restores the same state.
class TrialStart {
public:
    explicit TrialStart(const SceneSpec& spec);
    //! A fresh scene in that state, its dt and critical step from the scene's time.estimate; the
    //! engine's re-estimate at rebuilds is off (the trials step past the estimate on purpose).
    Scene make() const;
    const SceneSpec& spec() const { return spec_; }
    bool fault_fold() const { return spec_.fault_fold.enabled; }

private:
    SceneSpec spec_;
    Checkpoint settled_;
};

//! The dt onset of a scene: the largest factor of the critical-step estimate found stable and the
//! smallest found unstable (energy up 1000-fold, non-finite, or the guard; in a fault-fold scene,
//! where the energy is not summed, a free speed above max(1 m/s, 100 x the starting one)) in runs of
//! `steps` steps. Bisection from [lo, hi] to `resolution`.
struct OnsetScan {
    double stable = 0, unstable = 0;  //!< dt / estimate
    double estimate = 0;              //!< s: the scene's own (time.estimate)
    double local = 0, global = 0;     //!< s: both estimates of the start state
    double power = 0;                 //!< s: 2 / sqrt(lambda) of the power iteration (kStartIterations)
    int trials = 0;
};
OnsetScan scan_onset(const SceneSpec& spec, long steps, double lo = 0.5, double hi = 2.0, double resolution = 5e-4);
OnsetScan scan_onset(const TrialStart& start, long steps, double lo = 0.5, double hi = 2.0, double resolution = 5e-4);

//! One trial of the scan: true when `steps` steps at dt = factor x estimate stay bounded.
bool bounded_at(const SceneSpec& spec, double factor, long steps);

//! `steps` steps at dt = factor x estimate, the stability guard on: outcome "stable", "guard" (with
//! its message) or "unbounded" (the scan's criterion, the guard silent). criterion = false: the run
//! goes on past the criterion (marked "unbounded") until the guard stops it or `steps` are done.
FactorRun run_at(const TrialStart& start, double factor, long steps, bool criterion = true);

}  // namespace stratadem
