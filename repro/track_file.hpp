#pragma once
//! \file track_file.hpp  The JSON files of the analyses read from a run's particle tracks (interface_slip.json,
//! cover_faults.json): their geometry block, their atomic write into the run directory or another folder, and
//! the reading back of their per-snapshot records. Host only; one owner of what the two files share.
#include "repro/metrics_file.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {

//! The run's geometry as the track files write it (canonical frame).
nlohmann::json track_file_geometry(const RunGeometry& g);

//! Writes `doc` to OUT/NAME atomically, OUT = `out_dir` or, when empty, `run_dir` (created if missing); returns
//! the path. Throws std::runtime_error naming the folder or the file when it cannot be written.
std::string write_track_file(const std::string& run_dir, const std::string& out_dir, const char* name,
                             const nlohmann::json& doc);

//! The array "snapshots" of `j`, after checking that `j` is an object whose "format" is `format`; throws
//! std::invalid_argument naming what is missing (`what`: "an interface-slip file", ...).
const nlohmann::json& track_file_snapshots(const nlohmann::json& j, const char* format, const char* what);

//! `from_json` of the file `path`, parsed; std::runtime_error naming the file when it cannot be read, is not
//! JSON or `from_json` refuses it.
template <class FromJson>
auto read_track_file(const std::string& path, FromJson from_json) -> decltype(from_json(nlohmann::json()))
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read '" + path + "'");
    try {
        return from_json(nlohmann::json::parse(in));
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

}  // namespace stratadem
