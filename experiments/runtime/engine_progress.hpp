#pragma once
//! \file engine_progress.hpp  What a progress line says about the model: its largest speed and its
//! broken bonds (read from the engine only when a line is printed).
#include "experiments/runtime/progress.hpp"

namespace stratadem {

class Engine;

ProgressState progress_state(const Engine& e);

}  // namespace stratadem
