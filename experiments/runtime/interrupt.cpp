//! \file interrupt.cpp  SIGINT and SIGTERM as a request to stop at the next checkpoint (see interrupt.hpp).
#include "experiments/runtime/interrupt.hpp"

#include <csignal>

namespace stratadem {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_interrupt(int sig)
{
    g_signal = sig;
    std::signal(sig, SIG_DFL);  // a second Ctrl-C ends the process at once
}

}  // namespace

void catch_interrupts()
{
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
}

int interrupt_signal()
{
    return g_signal;
}

std::string signal_name(int signal)
{
    if (signal == SIGINT) return "SIGINT";
    if (signal == SIGTERM) return "SIGTERM";
    return "signal " + std::to_string(signal);
}

}  // namespace stratadem
