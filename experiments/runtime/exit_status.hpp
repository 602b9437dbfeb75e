#pragma once
//! \file exit_status.hpp  The exit status of every stratadem command (and of run_scene), by name. The
//! numbers are the process's exit status: the CLI converts once (exit_code), and a child's status (an int
//! from the OS, child_process.hpp) is compared through status_is.

namespace stratadem {

enum class ExitStatus {
    done = 0,           //!< finished as asked
    failed = 1,         //!< failed while running (an output not written, a member or case failed, a test failed)
    bad_input = 2,      //!< refused before running: options, scene, folder
    guard = 3,          //!< stopped by the stability guard
    not_reached = 4,    //!< `lab calibrate`: the targets were not reached within the tolerance
    interrupted = 130,  //!< `run`: stopped by SIGINT after writing a checkpoint (128 + 2, as a shell reports it)
    terminated = 143,   //!< `run`: stopped by SIGTERM after writing a checkpoint (128 + 15)
};

//! The process exit status of `s`.
constexpr int exit_code(ExitStatus s)
{
    return static_cast<int>(s);
}

//! Whether a child process's status (exit status, or -N when ended by signal N) is `s`.
constexpr bool status_is(int child_status, ExitStatus s)
{
    return child_status == exit_code(s);
}

}  // namespace stratadem
