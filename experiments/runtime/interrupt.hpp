#pragma once
//! \file interrupt.hpp  SIGINT (Ctrl-C) and SIGTERM (a batch system's time limit) stop a run at its next
//! point between chunks of steps where a checkpoint can be written: the runner writes one, logs how to
//! continue, and the process exits 130 (SIGINT) or 143 (SIGTERM). A second signal ends the process at once.
#include <stdexcept>
#include <string>

namespace stratadem {

//! Installs the handlers (the first signal only sets a flag; the handlers then revert to the default).
void catch_interrupts();

//! The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
int interrupt_signal();

//! "SIGINT", "SIGTERM", or "signal N".
std::string signal_name(int signal);

//! Thrown by a runner after it wrote its checkpoint and logged the interruption.
class RunInterrupted : public std::runtime_error {
public:
    RunInterrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
    int signal() const { return signal_; }

private:
    int signal_;
};

}  // namespace stratadem
