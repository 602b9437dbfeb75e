//! \file run.cpp  `stratadem run` (see run.hpp).
#include "experiments/commands/run.hpp"

namespace stratadem {

ExitStatus run_command(const RunOptions& options)
{
    return run_scene(options);
}

}  // namespace stratadem
