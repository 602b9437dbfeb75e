#pragma once
//! \file python_script.hpp  Finding the project's plotting scripts and running them (figures are drawn
//! by /usr/bin/python3 + matplotlib; a missing python is reported, never fatal).
#include <string>
#include <vector>

namespace stratadem {

//! scripts/<name> next to the binary's tree (walking up from its folder), else in the source tree
//! this binary was built from; "" if neither exists.
std::string find_script(const std::string& binary, const std::string& name);

//! Runs `python script args...` (child_process.hpp) with MPLBACKEND=Agg, its output appended to `log`;
//! waits. Returns false (after a note on stderr naming `who`) when python or the script is missing or it
//! fails.
bool run_python_script(const std::string& who, const std::string& script_name, const std::vector<std::string>& args,
                       const std::string& log, const std::string& python = "/usr/bin/python3");

}  // namespace stratadem
