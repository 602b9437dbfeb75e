#pragma once
//! \file interface_slip_run.hpp  The interface slip of a whole fault-fold run (`stratadem interface-slip`,
//! docs/metrics.md "Interface slip"): the increments between consecutive entries (frames every 25 m and
//! snapshots, in order of slip) accumulated per interface and bin, the cumulative profile at every snapshot
//! and each interface's slip zone at every entry, written to RUN_DIR/interface_slip.json. Host only.
#include "repro/horizons.hpp"
#include "repro/interface_slip.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace stratadem {

inline constexpr const char* interface_slip_file_name = "interface_slip.json";
inline constexpr const char* interface_slip_format = "stratadem-interface-slip-1";

struct InterfaceSlipRunRequest {
    std::string run_dir;  //!< a fault-fold run directory (config.resolved.toml, frames/, snapshots/)
    std::string out_dir;  //!< folder of interface_slip.json; "" = run_dir (created if missing)
    InterfaceSlipOptions options;
    //! m: the zone threshold is the largest of this, 3 x the interface's far-field noise and zone_slip_fraction
    //! x the fault slip (docs/metrics.md)
    double zone_threshold_m = 1.0;
    double zone_slip_fraction = 0.01;  //!< of the fault slip: the least cumulative interface slip of a zone
    //! m: an interface's slip zone is sought within this distance of the basement fault's up-dip line at the
    //! interface's height (x_f = tip_x - z_ref cot(dip))
    double zone_window_m = 1500.0;
    std::function<void(double slip_m, int entries)> progress;  //!< after each entry
};

struct InterfaceSlipRunResult {
    std::string path;  //!< of interface_slip.json
    int entries = 0, snapshots = 0, interfaces = 0;
};

//! What one snapshot of interface_slip.json says of the whole cover (its "summary"; docs/metrics.md, "Interface
//! slip"), over the interfaces measured there. Per interface, within the zone window of its fault line: up-dip
//! slip = max(0, -(most negative cumulative slip)), the flexural-slip sense over the monocline's limb (the upper
//! layer towards the footwall); down-dip slip = max(0, most positive).
struct InterfaceSlipSummary {
    double slip_m = 0.0;  //!< the snapshot's fault slip, m
    int interfaces = 0;
    double up_dip_m = metrics_nan;      //!< median over the interfaces of the up-dip slip, m
    double down_dip_m = metrics_nan;    //!< median over the interfaces of the down-dip slip, m
    double zone_width_m = metrics_nan;  //!< median over the interfaces of the slip zone's width (0: none), m
    double zone_widening =
        metrics_nan;  //!< least-squares slope of zone width against z_ref (interfaces with a zone), m/m
    double up_dip_zone_width_m = metrics_nan;   //!< the same for the up-dip slip zone (SlipSense::up_dip), m
    double up_dip_zone_widening = metrics_nan;  //!< the same for the up-dip slip zone, m/m
    double footwall_slide_m = metrics_nan;      //!< the largest |footwall far-field mean slip| of any interface, m
};

//! The summaries of interface_slip.json's snapshots, in its order. Throws std::invalid_argument naming what is
//! wrong when the document is not an interface-slip file.
std::vector<InterfaceSlipSummary> interface_slip_summaries_from_json(const nlohmann::json& document);

//! The same from the file `path` (std::runtime_error naming it when it cannot be read or parsed).
std::vector<InterfaceSlipSummary> read_interface_slip_file(const std::string& path);

//! Measures the run and writes OUT/interface_slip.json atomically. Throws AnalysisInputError
//! (repro/run_files.hpp: no frames, no usable configuration, an unreadable frame, fewer than two entries;
//! nothing written), std::invalid_argument for options out of range, std::runtime_error when the folder or the
//! file cannot be written.
InterfaceSlipRunResult interface_slip_run(const InterfaceSlipRunRequest& request);

}  // namespace stratadem
