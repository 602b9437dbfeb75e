//! \file run.cpp  `stratadem run` (see run.hpp).
#include "experiments/commands/run.hpp"

#include "experiments/runtime/interrupt.hpp"

namespace stratadem {

ExitStatus run_command(const RunOptions& options)
{
    catch_interrupts();  // Ctrl-C or SIGTERM: a checkpoint, then exit 130 or 143
    return run_scene(options);
}

}  // namespace stratadem
