#pragma once
//! \file run_command.hpp  `stratadem run SCENE.toml [--set k=v]... [--seed N] [--out DIR]`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stratadem {

struct RunOptions {
    std::string scene_file;
    std::vector<std::string> overrides;  //!< "key=value"
    std::optional<std::uint64_t> seed;
    std::string out;                     //!< "" = runs/<scene name>-seed<seed>
    std::string command_line;
    bool quiet = false;
};

//! Runs a scene: settle, bond, load; snapshots and log in the run directory. Exit status: 0 done,
//! 1 failed while running (e.g. a disk error; finished snapshots kept), 2 bad input (no run
//! directory, unless finished snapshots exist when a later time-step check refuses an explicit dt),
//! 3 stopped by the stability guard (finished snapshots kept).
int run_scene_command(const RunOptions& options);

} // namespace stratadem
