#pragma once
//! \file child_process.hpp  Run a program as a child process with a wall-time limit: a case that
//! hangs or crashes is contained, killed and reported instead of taking the caller with it.
#include <string>
#include <vector>

namespace stratadem {

struct ChildOutcome {
    int status = 0;          //!< exit status, or -N when ended by signal N
    bool timed_out = false;  //!< killed (SIGKILL) after the limit
    double wall_s = 0;       //!< seconds from start to end
};

//! Runs args[0] with args (no shell, no PATH search), stdin from /dev/null, stdout and stderr
//! appended to `log`. Waits at most `limit_s` seconds, then kills it. Throws std::runtime_error
//! when the child cannot be started.
ChildOutcome run_child(const std::vector<std::string>& args, const std::string& log, double limit_s);

//! Absolute path of the running program (/proc/self/exe).
std::string current_executable();

} // namespace stratadem
