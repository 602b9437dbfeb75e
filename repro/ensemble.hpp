#pragma once
//! \file ensemble.hpp  Ensembles of fault-fold runs that differ only in their random seed: the state of
//! a member's run directory (for resuming), and the aggregation of the members' metrics.json
//! (docs/metrics.md; read as repro/metrics_file.hpp's RunMetrics) into ensemble.json / ensemble.md (format
//! below, at aggregate_ensemble). The processes that run the members are experiments/commands/ensemble.*.
//!
//! Aggregation is deterministic: members are taken in seed order, every statistic is
//! repro/statistics.hpp's describe_sample, and nothing that depends on the machine, the time, the
//! output folder or the number of parallel jobs is written.
#include "repro/cover_faults_run.hpp"
#include "repro/interface_slip_run.hpp"
#include "repro/metrics_file.hpp"
#include "repro/trishear_fit.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace stratadem {

//! What a member's run directory holds.
enum class MemberState {
    absent,      //!< no directory
    incomplete,  //!< a directory without a finished run: killed, stopped by the guard or failed
    finished,    //!< the run finished (log.txt's last line starts with "done:") but metrics.json is missing
    analysed,    //!< finished and metrics.json exists (written atomically by `stratadem analyse`)
};

MemberState member_state(const std::string& run_dir);
const char* to_string(MemberState s);

//! True when the last non-empty line of `log_file` starts with "done:".
bool log_ends_with_done(const std::string& log_file);

//! One member as the ensemble saw it.
struct EnsembleMember {
    std::uint64_t seed = 0;
    std::string dir;          //!< relative to the ensemble folder, e.g. "members/seed-3"
    bool ok = false;          //!< ran (or had run) and was analysed
    int exit_status = 0;      //!< of the failing step when !ok: its exit status, -N killed by signal N, -1000 none
                              //!< (could not start, or exited 0 without a finished output)
    std::string failed_step;  //!< "run" or "analyse" when !ok
    std::string log;          //!< its stdout/stderr capture, relative to the ensemble folder
    RunMetrics metrics;       //!< its metrics.json when ok (read_metrics_file)
    std::vector<TrishearFitSummary> trishear;  //!< its trishear.json's fits (read_trishear_file); none: no file
    //! its interface_slip.json's snapshot summaries (read_interface_slip_file); none: no file
    std::vector<InterfaceSlipSummary> interface_slip;
    //! its cover_faults.json's snapshot summaries (read_cover_faults_file); none: no file
    std::vector<CoverFaultsSummary> cover_faults;
};

//! What the ensemble was.
struct EnsembleDescription {
    std::string scene;  //!< the scene file, as given
    std::string scene_name;
    std::vector<std::string> overrides;  //!< --set, in order
    std::uint64_t first_seed = 1;
    int seeds = 0;
    std::vector<double> slips{250, 500, 750, 1000, 1250, 1500};  //!< m: the per-slip statistics
    double slip_tolerance = 30.0;  //!< m: an entry within this of a target slip stands for it
    double confidence = 0.95;
};

//! One aggregated quantity.
struct EnsembleMetricInfo {
    std::string key, unit, description;
};
//! Quantities taken from one metrics.json entry (at each target slip and at the last entry).
const std::vector<EnsembleMetricInfo>& ensemble_entry_metrics();
//! Quantities taken from a metrics.json summary (one value per member).
const std::vector<EnsembleMetricInfo>& ensemble_summary_metrics();
//! Quantities taken from a member's trishear.json (its fit nearest each target slip): trishear_ps,
//! trishear_apical_deg, trishear_dip_deg, trishear_misfit_m.
const std::vector<EnsembleMetricInfo>& ensemble_trishear_metrics();
//! Quantities taken from a member's interface_slip.json (its snapshot nearest each target slip):
//! interface_up_dip_slip_m, interface_down_dip_slip_m, interface_slip_zone_width_m,
//! interface_slip_zone_widening, interface_up_dip_zone_width_m, interface_up_dip_zone_widening,
//! interface_footwall_slide_m.
const std::vector<EnsembleMetricInfo>& ensemble_interface_slip_metrics();
//! Quantities taken from a member's cover_faults.json (its snapshot nearest each target slip): cover_faults_n,
//! cover_faults_synthetic_n, cover_faults_antithetic_n, cover_faults_reaching_top_n,
//! cover_faults_antithetic_reaching_top_n, cover_fault_main_dip_deg, cover_fault_surface_dip_deg.
const std::vector<EnsembleMetricInfo>& ensemble_cover_fault_metrics();

//! The value of an entry metric (ensemble_entry_metrics) in one metrics.json entry; NaN when undefined.
double entry_metric(const MetricsEntry& entry, const std::string& key);
//! The value of a summary metric in a whole metrics.json; NaN when undefined.
double summary_metric(const RunMetrics& metrics, const std::string& key);
//! The value of a trishear metric (ensemble_trishear_metrics) of one fit; NaN when undefined.
double trishear_metric(const TrishearFitSummary& fit, const std::string& key);
//! Index of the entry of metrics.entries nearest to `slip` (the first of equals) if within `tolerance`, else -1.
int entry_near_slip(const RunMetrics& metrics, double slip, double tolerance);
//! Index of the fit whose entry's slip (TrishearFitSummary::slip_m) is nearest to `slip` (the first of equals)
//! if within `tolerance`, else -1: the fit that stands for a target slip, as entry_near_slip's entry does.
int trishear_fit_near_slip(const std::vector<TrishearFitSummary>& fits, double slip, double tolerance);

//! ensemble.json (format "stratadem-ensemble-1"): the description, the members,
//! metric definitions, and per metric {n, missing, mean, sd, min, max, median, ci95: [lo, hi],
//! ci95_half_width, values (per member in seed order, null when undefined or the member failed)} at every
//! target slip ("at_slip"), at each member's last entry ("final") and for the summary metrics ("summary").
//! When some member that is ok has trishear fits, every "at_slip" block also has the trishear metrics
//! (ensemble_trishear_metrics; a member without a fit within slip_tolerance of the target slip, or without
//! trishear.json, gives null) and "definitions" defines them; otherwise neither has them, so an ensemble
//! without trishear.json files gives the same bytes as before they existed. The same holds for the
//! interface-slip metrics (ensemble_interface_slip_metrics) and interface_slip.json, after the trishear ones, and
//! for the cover-fault metrics (ensemble_cover_fault_metrics) and cover_faults.json, after those.
//! `members` must be in seed order; failed members appear in "members" and as nulls in "values" only.
nlohmann::json aggregate_ensemble(const EnsembleDescription& description, const std::vector<EnsembleMember>& members);

//! A Markdown summary of an ensemble.json: members, the summary metrics, and one table per target slip
//! (the trishear, interface-slip and cover-fault metrics after the entry metrics) and for the final entries
//! (metrics with n = 0 left out); the definitions of those three only when the file defines them.
std::string ensemble_markdown(const nlohmann::json& ensemble);

}  // namespace stratadem
