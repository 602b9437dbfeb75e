#pragma once
//! \file provenance.hpp  Where a result came from: code revision, Kokkos build, run parameters.
//! Stored in every snapshot (snapshot_io.hpp) and printed at the top of logs and benchmark output.
#include <cstdint>
#include <string>

namespace stratadem {

//! Everything needed to say which code, build and input produced a result.
struct Provenance {
    std::string git_revision;     //!< `git describe --always --dirty` of the source tree at build time
    std::string kokkos_version;   //!< e.g. "3.4.1"
    std::string kokkos_backend;   //!< name of Kokkos::DefaultExecutionSpace, e.g. "Serial", "OpenMP", "Cuda"
    std::string command_line;     //!< the command line of the run, as one string
    std::string created_utc;      //!< ISO 8601 UTC time the record was made, e.g. "2024-05-01T12:00:00Z"
    std::string resolved_config;  //!< the fully resolved scene/run configuration (defaults filled), as text
    int threads = 0;              //!< concurrency of the default execution space
    std::uint64_t seed = 0;       //!< random seed of the run
    std::string scene_name;       //!< name of the scene
};

//! Fills a Provenance for the current build and process. Must be called after Kokkos::initialize
//! (throws std::runtime_error otherwise); created_utc is the current time.
Provenance make_provenance(std::uint64_t seed, const std::string& scene_name, const std::string& resolved_config,
                           const std::string& command_line);

//! Human-readable "key: value" lines (each ending in '\n') for logs and benchmark headers. The resolved
//! config, which may span several lines, comes last, each of its lines indented by two spaces.
std::string provenance_text(const Provenance& p);

}  // namespace stratadem
