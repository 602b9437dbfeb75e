#pragma once
//! \file text_file.hpp  The whole content of a (small) text file, for the host-side readers of run
//! directories: logs, resolved configurations, metrics.json, ensemble.json.
#include <filesystem>
#include <string>

namespace stratadem {

//! The bytes of the file at `path`, or "" when it does not exist or cannot be read (callers that must
//! tell those apart check existence first).
std::string read_text_file(const std::filesystem::path& path);

}  // namespace stratadem
