#pragma once
//! \file ensemble.hpp  `stratadem ensemble SCENE.toml --seeds N [--first-seed S] [-j J] [--set k=v]...
//! [--out DIR] [--wait-timeout SECONDS] [--quiet] [--no-trishear] [--no-interface-slip] [--no-cover-faults]`: N
//! runs of a fault-fold scene that differ only in their seed, their metrics, trishear fits, interface slip and
//! cover faults, and the ensemble statistics. The options are an
//! EnsembleRequest (experiments/studies/ensemble_runner.hpp, which says what the ensemble writes, how it
//! resumes, runs under mpirun, and its exit status).
#include "experiments/studies/ensemble_runner.hpp"

namespace stratadem {

using EnsembleOptions = EnsembleRequest;

//! Refuses (bad_input) N outside 1..1000000, J outside 1..4096, a --wait-timeout not > 0 and seeds past
//! 2^64; else runs the ensemble (run_ensemble).
ExitStatus ensemble_command(const EnsembleOptions& options);

}  // namespace stratadem
