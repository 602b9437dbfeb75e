#pragma once
//! \file ensemble_ranks.hpp  An ensemble shared by several processes without an MPI library
//! (ensemble_runner.hpp): under mpirun (the rank from the launcher's environment; rank 0 waits for the
//! others and aggregates) or as the tasks of a Slurm job array (SLURM_ARRAY_TASK_ID among
//! SLURM_ARRAY_TASK_COUNT; the tasks need not run at once, so none waits: the one that finds every other
//! task's marker when it ends aggregates). Each process writes a completion marker.
#include "repro/ensemble.hpp"

#include <cstdint>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

namespace stratadem {

struct EnsembleRank {
    int rank = 0, size = 1;
    std::string token;   //!< identifies this mpirun job or array job ("" when unknown)
    std::string source;  //!< which variables
    bool array = false;  //!< a Slurm job array's task (no waiting; the last to end aggregates)
};

//! The MPI rank from the launcher's environment (no MPI library), else the task of a Slurm job array:
//! rank (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP of SLURM_ARRAY_TASK_COUNT
//! (MIN 0 and STEP 1 when unset), the token SLURM_ARRAY_JOB_ID. Throws std::runtime_error naming the
//! variables when they are inconsistent (a task id outside the array), or when both an MPI launcher with
//! several ranks and a Slurm array are in the environment (one or the other shares the members).
EnsembleRank detect_rank();

//! DIR/ranks/rank-R.json.
std::string rank_marker(const std::filesystem::path& dir, int rank);

//! Failed members by seed (this rank's, and the other ranks' once rank 0 has read their markers).
using EnsembleFailures = std::map<std::uint64_t, EnsembleMember>;

//! Writes this rank's marker (rank, size, token, start time, failed members). Throws on a write error.
void write_rank_marker(const std::filesystem::path& dir, const EnsembleRank& rank, std::time_t started_unix,
                       const EnsembleFailures& failures);

//! Rank 0: waits (polling every 2 s, at most `timeout_s`) until every other rank's marker of this job is
//! there, and adds their failed members to `failures`. Returns false (after an error message) on a timeout.
bool wait_for_ranks(const std::filesystem::path& dir, const EnsembleRank& rank, std::time_t started_unix,
                    double timeout_s, bool quiet, EnsembleFailures& failures);

//! A Slurm array task: whether every other task's marker of this array job is there (their failed
//! members are added to `failures`). No waiting.
bool all_array_tasks_done(const std::filesystem::path& dir, const EnsembleRank& rank, EnsembleFailures& failures);

}  // namespace stratadem
