#pragma once
//! \file run_analysis.hpp  The analysis of a fault-fold run directory behind `stratadem analyse`
//! (experiments/commands/analyse.hpp is its CLI): the geometry from RUN_DIR/config.resolved.toml, every
//! frames/frame_NNNN.h5 and snapshots/snap_NNNN.h5 in order of slip, the metrics of each (repro/metrics.hpp),
//! the fault tip from the incremental strain over about 50 m of slip, a strain map between each pair of
//! consecutive snapshots (RUN_DIR/figures/strain_NNNN.png), and the summary (repro/run_summary.hpp): the
//! content of metrics.json, which repro/metrics_file.hpp writes. Host only: it reads the run's files and
//! writes nothing but the strain maps.
#include "repro/metrics_file.hpp"
#include "repro/run_files.hpp"

#include <functional>
#include <stdexcept>
#include <string>

namespace stratadem {

//! What is analysed, and how (the options of `stratadem analyse`, checked by the command).
struct RunAnalysisRequest {
    std::string run_dir;
    double threshold_deg = 3.0;        //!< θ_t of the monocline and fold-zone widths
    int breach_persist = 2;            //!< a breach must persist in this many following entries (frames, 25 m apart)
    double breach_min_offset_m = -1;   //!< m: least step of a breach; < 0: half the layer thickness
    double breach_torn_depth_m = 200;  //!< m of cover below the top pregrowth horizon a breach must have torn
};

//! An output the analysis could not write: the figures folder or a strain map (the command's failed).
struct AnalysisOutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

//! Called with the path of each strain map as soon as it is written.
using FileWritten = std::function<void(const std::string& path)>;

//! The metrics of every entry of `request.run_dir` (a frame at the slip of a snapshot is skipped: the
//! snapshot stands for it) and their summary, as metrics.json holds them (run_dir absolute); writes the
//! strain maps on the way. Throws AnalysisInputError or AnalysisOutputError as above.
RunMetrics analyse_run(const RunAnalysisRequest& request, const FileWritten& on_written);

}  // namespace stratadem
