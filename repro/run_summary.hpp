#pragma once
//! \file run_summary.hpp  The content of a run's metrics.json (repro/metrics_file.hpp) from the metrics of its
//! frames (repro/metrics.hpp): the record of each entry, and the summary over the entries (docs/metrics.md:
//! the breach, the noise floor, the dip profiles at 250 and 750 m, the tip height against slip, the final
//! state). repro/run_analysis.cpp reads a run's frames and calls these (for `stratadem analyse`).
#include "repro/breach.hpp"
#include "repro/metrics_file.hpp"

#include <vector>

namespace stratadem {

struct FaultFoldSpec;  // core/spec/scene_spec.hpp

//! The section of a fault-fold scene; the canonical frame has the hanging wall on the right.
RunGeometry run_geometry(const FaultFoldSpec& fault_fold);

AnalysisSettings analysis_settings(const HorizonOptions& horizons, const MetricOptions& metrics,
                                   double strain_window_m);

//! Everything of one frame but what needs the others (the file, the tip-height envelope, the strain tip and
//! map, the breach flags); `snapshot` entries carry each horizon's profile.
MetricsEntry metrics_entry(const FrameMetrics& frame, bool snapshot);

//! The summary over `entries` (in order of slip), whose tip_height_envelope_m, top_pregrowth_breach_evidence
//! and breached it sets.
RunSummary summarise_run(std::vector<MetricsEntry>& entries, const RunGeometry& geometry, double bin_width_m,
                         double threshold_deg, const BreachCriterion& criterion);

//! The pregrowth horizon of `entry` with the largest p95 limb dip (the first of equals); null when none has one.
const HorizonRecord* steepest_pregrowth(const MetricsEntry& entry);

//! Fanning of the growth strata at the last entry (docs/metrics.md, "Growth strata"): the least-squares slope
//! of each growth horizon's bed dip at the fault (hw_fault_dip_deg) against the slip of the first entry that
//! has it (its deposition, to within the frame spacing), in degrees per km of slip. Negative: the older
//! horizons are the more upturned (a fan that opens towards the younger strata). NaN with fewer than 3
//! growth horizons that have a dip at the fault.
struct GrowthFanning {
    int horizons = 0;
    double slope_deg_per_km = metrics_nan, r = metrics_nan;
};
GrowthFanning growth_fanning(const RunMetrics& metrics);

//! The angle between the pregrowth and the growth strata at the fault at the last entry (docs/metrics.md,
//! "Growth strata"): the top pregrowth horizon's bed dip at the fault (hw_fault_dip_deg, + = upturn) minus
//! that of the oldest growth horizon with one (to_oldest_deg: is the early growth parallel to the pregrowth?)
//! and minus that of the youngest (to_youngest_deg: the whole discordance). Growth horizons in order of
//! deposition (the slip of the first entry that has each, then its layer id). NaN where either dip is missing.
struct GrowthAngles {
    double to_oldest_deg = metrics_nan, to_youngest_deg = metrics_nan;
};
GrowthAngles growth_angles(const RunMetrics& metrics);

}  // namespace stratadem
