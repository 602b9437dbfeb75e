//! \file engine_progress.cpp  A progress line's model state (see engine_progress.hpp).
#include "experiments/runtime/engine_progress.hpp"

#include "kernels/bonds.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/engine.hpp"

namespace stratadem {

ProgressState progress_state(const Engine& e)
{
    ProgressState s;
    s.max_speed = fastest_particle(e.state()).speed;
    s.bonds_total = e.bonds().count;
    s.bonds_broken = s.bonds_total > 0 ? count_broken(e.bonds()) : 0;
    return s;
}

}  // namespace stratadem
