#pragma once
// Helpers of the restart tests (tests/robustness/test_restart_*.cpp): comparing the snapshots and
// frames of two run directories bit for bit, and a few file manipulations.
#include "core/io/snapshot_io.hpp"
#include "scene_helpers.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace stratadem::testing {

//! File names (not paths) of the .h5 files in run_dir/sub, sorted.
inline std::vector<std::string> h5_names(const std::string& run_dir, const std::string& sub)
{
    std::vector<std::string> out;
    for (const auto& p : files_with_suffix((std::filesystem::path(run_dir) / sub).string(), ".h5"))
        out.push_back(std::filesystem::path(p).filename().string());
    return out;
}

//! "" when run_dir_b/sub holds the same .h5 files as run_dir_a/sub (or, with `names`, those) with
//! bit-identical datasets; else what differs.
inline std::string compare_outputs(const std::string& a, const std::string& b, const std::string& sub,
                                   std::vector<std::string> names = {})
{
    if (names.empty()) {
        names = h5_names(a, sub);
        if (names != h5_names(b, sub)) return sub + ": other files";
    }
    std::string out;
    for (const auto& n : names) {
        const std::string rel = sub + "/" + n;
        const auto diff = differing_arrays(read_snapshot(a + "/" + rel), read_snapshot(b + "/" + rel));
        for (const auto& d : diff) out += rel + ":" + d + " ";
    }
    return out;
}

inline void append_line(const std::string& path, const std::string& line)
{
    std::ofstream(path, std::ios::app) << line << "\n";
}

}  // namespace stratadem::testing
