#pragma once
//! \file scene_run.hpp  One run of a scene file into its run directory, from the start or resumed from its
//! newest good checkpoint: what `stratadem run` does (experiments/commands/run.hpp is its CLI), and what the
//! stability study and the FaultFold bench run. Generic scenes run through generic_run.hpp, fault-fold scenes
//! through fault_fold.hpp.
#include "experiments/runtime/exit_status.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stratadem {

struct SceneRunRequest {
    std::string scene_file;
    std::vector<std::string> overrides;  //!< "key=value"
    std::optional<std::uint64_t> seed;
    std::string out;  //!< "" = runs/<scene name>-seed<seed>
    std::string command_line;
    bool quiet = false;
    std::string resume;  //!< "" = a new run; else the run directory to continue (--resume)
};

//! Runs a scene: settle, bond, load; snapshots and log in the run directory. Exit status: done (0),
//! failed (1) while running (e.g. a disk error; finished snapshots kept), bad_input (2: no run
//! directory, unless finished snapshots exist when a later time-step check refuses an explicit dt),
//! guard (3) stopped by the stability guard (finished snapshots kept).
//! With `resume`: continues the run in that directory from its newest good checkpoint (a damaged one
//! is refused with a message and the one before it used) with its recorded configuration. Exit status
//! as above; also done when the run is already finished (nothing to do), bad_input when the directory is
//! not a run directory, is in use by another process, has no good checkpoint or was stopped by bad input
//! (its files are left as they are), guard when the guard had stopped it (resuming would repeat that).
ExitStatus run_scene(const SceneRunRequest& request);

}  // namespace stratadem
