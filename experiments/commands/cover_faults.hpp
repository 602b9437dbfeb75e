#pragma once
//! \file cover_faults.hpp  `stratadem cover-faults RUN_DIR [--growth] [--window M] [--min-height M] [--out DIR]`:
//! the faults of the pregrowth cover (or, with --growth, of the growth strata) at every snapshot of a fault-fold
//! run from its incremental strain (docs/metrics.md, "Cover faults").
#include "experiments/runtime/exit_status.hpp"

#include <string>

namespace stratadem {

struct CoverFaultsCommandOptions {
    std::string run_dir;
    double window_m = 50.0;          //!< m of slip of the incremental strain
    double min_height_m = 300.0;     //!< m: least vertical extent of a fault trace
    double max_run_width_m = 500.0;  //!< m: widest strained run of a slab that a fault trace crosses
    std::string out;                 //!< folder of the file and the figure; "" = RUN_DIR
    bool growth = false;             //!< the growth strata's faults (growth_faults.json) instead of the pregrowth's
    bool quiet = false;
};

//! Writes OUT/cover_faults.json (with growth: growth_faults.json) atomically (repro/cover_faults_run.hpp), then
//! OUT/figures/cover_faults.png (growth_faults.png) through scripts/plot_cover_faults.py. Exit status: done; bad_input
//! (a window not in (0, 500] m, a least height < 0, a run width <= 0, no frames or configuration, not a fault-fold run,
//! no snapshot with an entry a window before it); failed (an output not written).
ExitStatus cover_faults_command(const CoverFaultsCommandOptions& options);

}  // namespace stratadem
