#pragma once
//! \file ensemble_ranks.hpp  An ensemble under mpirun without an MPI library (ensemble_runner.hpp): the rank
//! from the launcher's environment, each rank's completion marker, and rank 0's wait for the others.
#include "repro/ensemble.hpp"

#include <cstdint>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

namespace stratadem {

struct EnsembleRank {
    int rank = 0, size = 1;
    std::string token;   //!< identifies this mpirun job ("" when unknown)
    std::string source;  //!< which variables
};

//! The MPI rank from the launcher's environment (no MPI library).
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

}  // namespace stratadem
