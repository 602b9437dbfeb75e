#pragma once
//! \file generic_run.hpp  A generic scene's stages (docs/scenes.md, [stages]): settle with the bodies
//! paused, layers by height, bonds and a new time step after settling, then the run; snapshots every
//! output.snapshot_every, thermo.csv, and restart checkpoints. Fault-fold scenes run through fault_fold.hpp.
#include "core/io/checkpoint_io.hpp"
#include "experiments/scenes/scene_builder.hpp"

namespace stratadem {

class RunDirectory;
struct Provenance;

//! Runs the stages of `scene` into `dir`; with `resume` (a checkpoint whose engine and run-directory state
//! are already restored: restore_run()), continues from it. Throws GuardError if the guard trips.
void run_generic_scene(Scene& scene, RunDirectory& dir, const Provenance& prov, bool quiet,
                       const Checkpoint* resume = nullptr);

}  // namespace stratadem
