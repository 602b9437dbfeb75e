#pragma once
//! \file child_process.hpp  The one way this program starts another: posix_spawn (no code of ours runs in
//! the child before it execs, so it is safe once threads exist), no shell, no PATH search, stdin from /dev/null,
//! stdout and stderr into a log file, extra environment variables. A child can be waited for with a
//! wall-time limit (a case that hangs or crashes is contained, killed and reported instead of taking the
//! caller with it), or started and polled (several at a time).
#include <optional>
#include <string>
#include <sys/types.h>
#include <utility>
#include <vector>

namespace stratadem {

//! The status of a child that could not be waited for, or that ended in neither of the usual ways.
constexpr int kNoChildStatus = -1000;

struct SpawnOptions {
    SpawnOptions(std::string log_file, bool append_to_log = true, std::vector<std::string> extra_env = {},
                 bool die_with_this_parent = false)
        : log(std::move(log_file)), append(append_to_log), env(std::move(extra_env)),
          die_with_parent(die_with_this_parent)
    {
    }
    std::string log;               //!< stdout and stderr go to this file (created 0644)
    bool append = true;            //!< append to `log`; false: truncate it
    std::vector<std::string> env;  //!< "NAME=value": added to this process's environment (replacing NAME)
    //! The child, a stratadem binary, is killed (SIGKILL) when this thread dies: it gets STRATADEM_PARENT_PID
    //! and its CLI calls die_with_parent_if_asked() first (PR_SET_PDEATHSIG cannot be set through posix_spawn).
    bool die_with_parent = false;
};

//! Starts args[0] with args. Throws std::runtime_error when the log cannot be opened ("cannot open
//! 'LOG': ...") or the program cannot be started ("cannot start 'PROGRAM': ...").
pid_t start_child(const std::vector<std::string>& args, const SpawnOptions& options);

//! Reaps the child if it has ended: its status (exit status, -N when ended by signal N, kNoChildStatus
//! when it cannot be waited for); nullopt while it runs.
std::optional<int> poll_child(pid_t pid);

//! Waits for the child to end; its status as poll_child gives it.
int wait_child(pid_t pid);

//! Kills the child (SIGKILL) and reaps it; its status.
int kill_child(pid_t pid);

//! "exit status N" or "killed by signal N" (a status as poll_child gives it).
std::string describe_status(int status);

struct ChildOutcome {
    int status = 0;          //!< as poll_child gives it
    bool timed_out = false;  //!< killed (SIGKILL) after the limit
    double wall_s = 0;       //!< seconds from start to end
};

//! Runs args[0] with args, stdout and stderr appended to `log`. Waits at most `limit_s` seconds, then
//! kills it. Throws std::runtime_error when the child cannot be started.
ChildOutcome run_child(const std::vector<std::string>& args, const std::string& log, double limit_s);

//! Absolute path of the running program (/proc/self/exe). Throws std::runtime_error when unreadable.
std::string current_executable();

//! In a child started with SpawnOptions::die_with_parent: asks for SIGKILL when the parent dies, and
//! exits (127) if the parent is already gone. Does nothing otherwise. Call it first, before any thread.
void die_with_parent_if_asked();

}  // namespace stratadem
