//! \file ensemble.cpp  `stratadem ensemble`: the options checked, then the ensemble run (see ensemble.hpp).
#include "experiments/commands/ensemble.hpp"

#include <cstdint>
#include <string>

namespace stratadem {

ExitStatus ensemble_command(const EnsembleOptions& o)
{
    if (o.seeds < 1)
        return ensemble_error(ExitStatus::bad_input,
                              "--seeds must be at least 1 (got " + std::to_string(o.seeds) + ")");
    if (o.seeds > 1000000)
        return ensemble_error(ExitStatus::bad_input,
                              "--seeds must be at most 1000000 (got " + std::to_string(o.seeds) + ")");
    if (o.jobs < 1)
        return ensemble_error(ExitStatus::bad_input, "-j must be at least 1 (got " + std::to_string(o.jobs) + ")");
    if (o.jobs > 4096)
        return ensemble_error(ExitStatus::bad_input, "-j must be at most 4096 (got " + std::to_string(o.jobs) + ")");
    if (!(o.wait_timeout_s > 0)) return ensemble_error(ExitStatus::bad_input, "--wait-timeout must be > 0");
    if (o.first_seed > UINT64_MAX - static_cast<std::uint64_t>(o.seeds - 1))
        return ensemble_error(ExitStatus::bad_input, "--first-seed + --seeds overflows a 64-bit seed");
    return run_ensemble(o);
}

}  // namespace stratadem
