#pragma once
//! \file trishear.hpp  `stratadem trishear RUN_DIR [--at 250,500,750] [--fix-dip] [--out DIR]`: the trishear
//! model fitted to the pregrowth horizons of an analysed fault-fold run (docs/trishear.md).
#include "experiments/runtime/exit_status.hpp"
#include "repro/trishear_fit.hpp"

#include <string>
#include <vector>

namespace stratadem {

struct TrishearOptions {
    std::string run_dir;
    std::vector<double> at_slip_m = default_trishear_slips();  //!< m of slip: the snapshot nearest each is fitted
    bool fix_dip = false;                                 //!< the dip fixed to the basement's (else 60–80° searched)
    double step_m = 25.0;                                 //!< m of slip: restoration step during the search
    std::string out;                                      //!< folder of trishear.json and the figures; "" = RUN_DIR
    bool quiet = false;
};

//! Reads RUN_DIR/metrics.json (`stratadem analyse RUN_DIR` writes it), fits each target slip and writes
//! OUT/trishear.json atomically (repro/trishear_fit.hpp: fit_run_trishear, what `stratadem ensemble` runs for
//! each member too), then OUT/figures/trishear_NNNN.png (NNNN: the slip in m) through scripts/plot_trishear.py.
//! A target more than 12.5 m beyond the run's last snapshot entry is skipped, and two targets of the same
//! snapshot entry are fitted once (a note on stderr each). Exit status: done; bad_input (no run directory or
//! metrics.json, a target slip not > 0, a step not in (0, 100] m, no target within the run, a run without
//! usable horizons); failed (an output not written).
ExitStatus trishear_command(const TrishearOptions& options);

}  // namespace stratadem
