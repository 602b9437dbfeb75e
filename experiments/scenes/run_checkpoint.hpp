#pragma once
//! \file run_checkpoint.hpp  Restart checkpoints of a running scene: when one is due, what goes in
//! besides the runner's own schedule ("run.*" entries), and the newest good one to resume from.
#include "core/io/checkpoint_io.hpp"
#include "experiments/scenes/scene_builder.hpp"

#include <chrono>
#include <string>
#include <vector>

namespace stratadem {

class RunDirectory;

//! When the next checkpoint is due: every `every` units of the run's progress (m of slip or s of model
//! time; 0 = never by progress) or `every_wall` s of wall time (0 = never by wall time). Checkpoints
//! only read the state, so when they fall never changes the run.
class CheckpointClock {
public:
    CheckpointClock(double every, double every_wall, double progress_now = 0.0);
    bool due(double progress) const;
    //! One was written at `progress`: the next mark moves past it and the wall clock restarts.
    void written(double progress);
    double next() const { return next_; }
    void set_next(double next) { next_ = next; }

private:
    double every_, every_wall_, next_;
    std::chrono::steady_clock::time_point last_;
};

//! Adds the engine, the time step and the run directory's counters to c (which holds the runner's
//! "run.*" entries), writes it as the run's next checkpoint and logs it. Returns the file.
std::string write_run_checkpoint(const Scene& scene, RunDirectory& dir, const Provenance& prov, Checkpoint& c);

//! After the checkpoint `file` that a SIGINT or SIGTERM asked for (runtime/interrupt.hpp): logs
//! "interrupted by SIG at step N (where); continue with: stratadem run --resume DIR" and throws
//! RunInterrupted with that line.
[[noreturn]] void stop_interrupted(const Scene& scene, RunDirectory& dir, int signal, const std::string& where,
                                   const std::string& file);

//! Restores what write_run_checkpoint() added (the runner restores its "run.*" entries itself).
void restore_run(Scene& scene, RunDirectory& dir, const Checkpoint& c);

struct LoadedCheckpoint {
    Checkpoint data;
    std::string path;
    Provenance prov;
};

//! The newest checkpoint in run_dir/checkpoints that reads back whole and belongs to this run
//! (its recorded configuration is `resolved_config`). Each one refused on the way is described in
//! `rejected` ("path: reason"). Throws std::runtime_error when there is no good one.
LoadedCheckpoint load_newest_checkpoint(const std::string& run_dir, const std::string& resolved_config,
                                        std::vector<std::string>& rejected);

}  // namespace stratadem
