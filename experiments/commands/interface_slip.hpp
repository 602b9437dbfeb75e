#pragma once
//! \file interface_slip.hpp  `stratadem interface-slip RUN_DIR [--bin M] [--threshold M] [--out DIR]`: slip on
//! the pregrowth layer interfaces of a fault-fold run from its particle tracks (docs/metrics.md, "Interface
//! slip").
#include "experiments/runtime/exit_status.hpp"

#include <string>

namespace stratadem {

struct InterfaceSlipCommandOptions {
    std::string run_dir;
    double bin_width_m = 100.0;  //!< m: x bins of the profiles
    double threshold_m = 1.0;    //!< m: least cumulative slip of a zone (1% of the fault slip or 3 x the
                                 //!< far-field noise if larger)
    std::string out;             //!< folder of interface_slip.json and the figure; "" = RUN_DIR
    bool quiet = false;
};

//! Measures every increment between consecutive entries of RUN_DIR, writes OUT/interface_slip.json atomically
//! (repro/interface_slip_run.hpp), then OUT/figures/interface_slip.png through scripts/plot_interface_slip.py
//! (with the trishear zones where RUN_DIR/trishear.json exists). Exit status: done; bad_input (a bin width not
//! in (0, 1000] m, a threshold < 0, no frames or configuration, not a fault-fold run, a single entry); failed
//! (an output not written).
ExitStatus interface_slip_command(const InterfaceSlipCommandOptions& options);

}  // namespace stratadem
