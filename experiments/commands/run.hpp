#pragma once
//! \file run.hpp  `stratadem run SCENE.toml [--set k=v]... [--seed N] [--out DIR]` and
//! `stratadem run --resume RUN_DIR`: the options are a SceneRunRequest (experiments/scenes/scene_run.hpp,
//! which says what the run does and its exit status).
#include "experiments/scenes/scene_run.hpp"

namespace stratadem {

using RunOptions = SceneRunRequest;

ExitStatus run_command(const RunOptions& options);

}  // namespace stratadem
