#pragma once
//! \file cover_faults_run.hpp  The cover faults of a whole fault-fold run (`stratadem cover-faults`,
//! docs/metrics.md "Cover faults"): at every snapshot, the traces of the pregrowth cover's (or the growth
//! strata's) incremental strain since the entry about `window_m` of slip before it (frames are 25 m apart),
//! written to RUN_DIR/cover_faults.json (growth_faults.json) with a summary per snapshot. Host only.
#include "repro/cover_faults.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace stratadem {

inline constexpr const char* cover_faults_file_name = "cover_faults.json";
inline constexpr const char* growth_faults_file_name = "growth_faults.json";
inline constexpr const char* cover_faults_format = "stratadem-cover-faults-1";

//! Whose faults are traced: the free pregrowth elements (package 0) or the free growth elements (packages >= 1).
enum class FaultStrata { pregrowth, growth };

//! "pregrowth", "growth": the file's "strata".
const char* fault_strata_name(FaultStrata s);

//! cover_faults.json for the pregrowth, growth_faults.json for the growth strata.
const char* faults_file_name(FaultStrata s);

struct CoverFaultsRunRequest {
    std::string run_dir;  //!< a fault-fold run directory (config.resolved.toml, frames/, snapshots/)
    std::string out_dir;  //!< folder of the file; "" = run_dir (created if missing)
    FaultStrata strata = FaultStrata::pregrowth;
    CoverFaultOptions options;
    double window_m = 50.0;      //!< m of slip of the incremental strain (the strain tip's window)
    double top_reach_m = 200.0;  //!< m: a trace whose top lies at most this far below the cover's top reaches it
    std::function<void(double slip_m, int entries)> progress;  //!< after each entry read
};

//! What one snapshot of cover_faults.json says (its "summary"; docs/metrics.md, "Cover faults"). The counts are
//! doubles for the ensemble statistics, which take every quantity as one.
struct CoverFaultsSummary {
    double slip_m = 0.0, from_slip_m = 0.0;  //!< the snapshot's fault slip and that of the strain's start, m
    double faults = 0, synthetic = 0, antithetic = 0;
    double reaching_top = 0, synthetic_reaching_top = 0, antithetic_reaching_top = 0;  //!< top_depth <= top_reach_m
    //! the main fault: the trace carrying most strain
    double main_dip_deg = metrics_nan, main_near_surface_dip_deg = metrics_nan, main_top_depth_m = metrics_nan;
    std::string main_sense;  //!< "synthetic", "antithetic"; "" without a fault
    //! the near-surface dip of the trace carrying most strain among those reaching the top (NaN: none)
    double surface_fault_dip_deg = metrics_nan;
};

//! The summaries of cover_faults.json's snapshots, in its order; std::invalid_argument naming what is wrong
//! when the document is not a cover-faults file.
std::vector<CoverFaultsSummary> cover_faults_summaries_from_json(const nlohmann::json& document);

//! The same from the file `path` (std::runtime_error naming it when it cannot be read or parsed).
std::vector<CoverFaultsSummary> read_cover_faults_file(const std::string& path);

struct CoverFaultsRunResult {
    std::string path;  //!< of cover_faults.json
    int entries = 0;   //!< read
    int measured = 0;  //!< snapshots with an entry about a window before them
};

//! Measures the run and writes OUT/faults_file_name(strata) atomically. Throws AnalysisInputError
//! (repro/run_files.hpp: no frames, no usable configuration, an unreadable frame, no snapshot with an entry a
//! window before it; nothing written), std::invalid_argument for options out of range, std::runtime_error when
//! the folder or the file cannot be written.
CoverFaultsRunResult cover_faults_run(const CoverFaultsRunRequest& request);

}  // namespace stratadem
