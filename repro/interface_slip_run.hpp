#pragma once
//! \file interface_slip_run.hpp  The interface slip of a whole fault-fold run (`stratadem interface-slip`,
//! docs/metrics.md "Interface slip"): the increments between consecutive entries (frames every 25 m and
//! snapshots, in order of slip) accumulated per interface and bin, the cumulative profile at every snapshot
//! and each interface's slip zone at every entry, written to RUN_DIR/interface_slip.json. Host only.
#include "repro/interface_slip.hpp"

#include <functional>
#include <string>

namespace stratadem {

inline constexpr const char* interface_slip_file_name = "interface_slip.json";
inline constexpr const char* interface_slip_format = "stratadem-interface-slip-1";

struct InterfaceSlipRunRequest {
    std::string run_dir;  //!< a fault-fold run directory (config.resolved.toml, frames/, snapshots/)
    std::string out_dir;  //!< folder of interface_slip.json; "" = run_dir (created if missing)
    InterfaceSlipOptions options;
    //! m: the zone threshold is the larger of this and 3 x the interface's far-field noise (docs/metrics.md)
    double zone_threshold_m = 1.0;
    //! m: an interface's slip zone is sought within this distance of the basement fault's up-dip line at the
    //! interface's height (x_f = tip_x - z_ref cot(dip))
    double zone_window_m = 1500.0;
    std::function<void(double slip_m, int entries)> progress;  //!< after each entry
};

struct InterfaceSlipRunResult {
    std::string path;  //!< of interface_slip.json
    int entries = 0, snapshots = 0, interfaces = 0;
};

//! Measures the run and writes OUT/interface_slip.json atomically. Throws AnalysisInputError
//! (repro/run_files.hpp: no frames, no usable configuration, an unreadable frame, fewer than two entries;
//! nothing written), std::invalid_argument for options out of range, std::runtime_error when the folder or the
//! file cannot be written.
InterfaceSlipRunResult interface_slip_run(const InterfaceSlipRunRequest& request);

}  // namespace stratadem
