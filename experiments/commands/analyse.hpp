#pragma once
//! \file analyse.hpp  `stratadem analyse RUN_DIR [--threshold DEG]`: structural metrics of every
//! frame and snapshot of a fault-fold run directory (docs/metrics.md), written to RUN_DIR/metrics.json,
//! with strain maps RUN_DIR/figures/strain_NNNN.png between consecutive snapshots. The options are a
//! RunAnalysisRequest (repro/run_analysis.hpp, the analysis itself).
#include "experiments/runtime/exit_status.hpp"
#include "repro/run_analysis.hpp"

#include <string>

namespace stratadem {

using AnalyseOptions = RunAnalysisRequest;

//! Reads RUN_DIR/config.resolved.toml (the [fault_fold] geometry), then every frames/frame_NNNN.h5 and
//! snapshots/snap_NNNN.h5 in order of slip (a frame at the slip of a snapshot is skipped: the snapshot
//! stands for it), computes the metrics of each, and writes RUN_DIR/metrics.json atomically (format
//! "stratadem-metrics-1": "entries" per slip and a "summary") and RUN_DIR/figures/strain_NNNN.png for each
//! pair of snapshots N-1, N. Prints each file written on stdout. Exit status: done (0); bad_input (2:
//! missing run directory, no frames or snapshots, a missing or unusable config.resolved.toml, an unreadable
//! frame, a threshold not in (0, 90), --breach-persist not in 0..1000, --breach-torn-depth not in [0, 1e5));
//! failed (1) an output could not be written. Errors go to stderr.
ExitStatus analyse_run_directory(const AnalyseOptions& options);

}  // namespace stratadem
