#pragma once
//! \file metrics_file.hpp  metrics.json (format "stratadem-metrics-1", docs/metrics.md): the typed content
//! of the file `stratadem analyse` writes (RunMetrics) and its writer and reader, the one owner of its keys.
//! `stratadem ensemble` (repro/ensemble.hpp) reads its members' files through read_metrics_file; how the
//! content is computed from a run's frames is repro/run_summary.hpp. NaN is written as null and read back
//! as NaN; a number the reader does not find (absent, null or of another type) reads as NaN, anything else
//! it does not find keeps the default below.
#include "repro/bond_band.hpp"
#include "repro/metrics.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

inline constexpr char metrics_file_name[] = "metrics.json";  //!< in the run directory

//! Per dip threshold θ_t (deg) a width (m), as HorizonMetrics::widths; written as {"3": w, ...}, read back in
//! the order of those keys.
using WidthsByThreshold = std::vector<std::pair<double, double>>;

//! What a horizon and its summary copy (DipProfileAt::pregrowth) both carry.
struct HorizonBrief {
    int layer = -1;
    double z_ref_m = metrics_nan;
    double limb_dip_p95_deg = metrics_nan, limb_dip_max_deg = metrics_nan, limb_dip_mean_deg = metrics_nan;
    double width_m = 0.0;  //!< of the monocline zone at θ_t
    WidthsByThreshold widths_m;
    std::optional<TanhFit> tanh_fit;  //!< when the fit converged (TanhFit::ok; `ok` itself is not written)
    bool offset = false;
};

//! The binned trace of a horizon (snapshot entries only); heights and dips rounded to 0.01.
struct HorizonProfile {
    double x0_m = 0.0, dx_m = 0.0;  //!< first bin centre, bin width
    int split = 0;                  //!< first hanging-wall bin
    std::vector<double> z_m, z_raw_m, dip_deg;
};

//! One horizon of an entry: its trace (repro/horizons.hpp), metrics (repro/metrics.hpp) and bonds.
struct HorizonRecord : HorizonBrief {
    int package = 0;
    std::vector<int> merged_layers;  //!< not written when empty
    double regional_dip_deg = metrics_nan, limb_x_m = metrics_nan;
    std::optional<std::array<double, 2>> zone_m;  //!< [x0, x1] of the monocline zone; none when it is empty
    bool jumped = false, disconnected = false, ends_apart = false;
    int components = 0;
    LayerBonds bonds;
    double jump_m = 0.0, split_x_m = metrics_nan, throw_m = metrics_nan;
    double z_fault_fw_m = metrics_nan, z_fault_hw_m = metrics_nan, hw_fault_dip_deg = metrics_nan;
    double syncline_width_m = metrics_nan, anticline_width_m = metrics_nan;
    std::optional<HorizonProfile> profile;  //!< not written when none
};

//! The fault tip from incremental strain, from the entry `from_slip_m` to this one.
struct EntryStrainTip {
    StrainTip tip;
    double from_slip_m = 0.0;
};

//! One frame or snapshot of the run, in order of slip.
struct MetricsEntry {
    double slip_m = 0.0;
    std::string file;  //!< relative to the run directory
    bool snapshot = false;
    int top_pregrowth_layer = -1;
    bool top_pregrowth_offset = false;
    double tip_height_m = 0.0, tip_height_envelope_m = 0.0;  //!< the envelope: running maximum over the entries
    int tip_layer = -1;
    double highest_offset_height_m = 0.0;
    int highest_offset_layer = -1, highest_offset_growth_layer = -1;
    WideningFit widening, widening_fit;
    double max_syncline_width_m = metrics_nan, max_anticline_width_m = metrics_nan;
    BondBand bond_band;
    std::vector<HorizonRecord> horizons;
    std::vector<GrowthMetrics> growth;  //!< one per growth package present (the per-bin thickness is not written)
    std::optional<EntryStrainTip> strain_tip;  //!< not written when none
    std::string strain_map;                    //!< figures/strain_NNNN.png, relative; not written when empty
    bool top_pregrowth_breach_evidence = false, breached = false;
};

//! The section as the run had it (x_frame: whether the metrics are mirrored, in words).
struct RunGeometry {
    double width_m = 0.0, height_m = 0.0, tip_x_m = 0.0, dip_deg = 0.0;
    std::string hanging_wall;  //!< "right" or "left"
    double canonical_tip_x_m = 0.0;
    std::string x_frame;
};

//! The breach criterion used (repro/breach.hpp) and its other slips.
struct BreachRecord {
    double min_offset_m = 0.0, torn_depth_m = 0.0;
    int persist_entries = 0;
    double first_offset_slip_m = metrics_nan, split_slip_m = metrics_nan;
    double untorn_step_slip_m = metrics_nan, torn_top_slip_m = metrics_nan;
};

//! The first entry's pregrowth horizons: what noise alone gives.
struct NoiseFloor {
    double slip_m = 0.0;
    double median_limb_dip_p95_deg = metrics_nan, max_limb_dip_p95_deg = metrics_nan, median_width_m = metrics_nan;
};

//! The pregrowth horizons of the entry nearest a target slip (snapshots first).
struct DipProfileAt {
    double slip_m = 0.0;
    std::vector<HorizonBrief> pregrowth;
    double max_limb_dip_p95_deg = metrics_nan, max_limb_dip_max_deg = metrics_nan;
    int max_limb_dip_p95_layer = -1;
    WideningFit widening, widening_fit;
    bool top_pregrowth_offset = false;
};

struct GrowthAtSlip {
    double slip_m = 0.0;
    std::vector<GrowthMetrics> growth;
};

//! The last entry, in brief.
struct FinalEntry : GrowthAtSlip {
    double max_syncline_width_m = metrics_nan, max_anticline_width_m = metrics_nan;
    WideningFit widening, widening_fit;
};

using SlipSeries = std::vector<std::array<double, 2>>;  //!< [slip m, value] per entry

//! Propagation-to-slip ratios P/S (docs/metrics.md, "P/S"): the advance of a tip along the fault per m of slip,
//! tip heights above the basement top divided by sin(dip); each NaN where its series is empty.
struct PropagationToSlip {
    double tip_height = metrics_nan;  //!< least-squares slope through the origin of the tip-height envelope
    double strain_tip = metrics_nan;  //!< ... of the strain tip's height (its running maximum)
    double bond_band = metrics_nan;   //!< ... of the broken-bond band's highest point (its running maximum)
    double breach = metrics_nan;      //!< the top pregrowth horizon's height / sin(dip) / the breach slip
};

struct RunSummary {
    RunGeometry geometry;
    double bin_width_m = 0.0, threshold_deg = 0.0;
    double breach_slip_m = metrics_nan, breach_slip_snapshots_m = metrics_nan;
    BreachRecord breach_criterion;
    bool bond_band_available = false;
    double bond_band_breach_slip_m = metrics_nan;
    std::optional<NoiseFloor> noise_floor;  //!< not written when none (no entries)
    std::optional<int> top_pregrowth_bonded_blocks_at_start;
    std::optional<DipProfileAt> at_250m, at_750m;
    SlipSeries tip_height_vs_slip, strain_tip_height_vs_slip, bond_band_height_vs_slip;
    double propagation_to_slip = metrics_nan;  //!< the vertical slope of the envelope, with an intercept (older)
    PropagationToSlip ps;
    double max_syncline_width_after_breach_m = metrics_nan, max_anticline_width_after_breach_m = metrics_nan;
    std::optional<FinalEntry> final_entry;  //!< "final"; not written when none (no entries)
    std::vector<GrowthAtSlip> growth_at_snapshots;
};

//! The parameters of the analysis ("options").
struct AnalysisSettings {
    double threshold_deg = 0.0;
    std::vector<double> sensitivity_deg;
    double bin_width_m = 0.0, offset_threshold_m = 0.0, dip_baseline_m = 0.0;
    int smooth_bins = 0, min_elements = 0, dip_half_bins = 0;
    double far_field_m = 0.0, growth_far_field_m = 0.0, growth_window_m = 0.0, growth_fault_reach_m = 0.0;
    double fault_dip_reach_m = 0.0, strain_window_m = 0.0, bond_band_surface_depth_m = 0.0;
};

//! The whole of metrics.json.
struct RunMetrics {
    std::string run_dir, scene;
    AnalysisSettings options;
    RunSummary summary;
    std::vector<MetricsEntry> entries;
};

nlohmann::json metrics_json(const RunMetrics& metrics);
//! Throws std::invalid_argument unless `j` is an object with "entries".
RunMetrics metrics_from_json(const nlohmann::json& j);

//! metrics_json, indented by one space, written atomically (core/io/atomic_file.hpp); throws std::runtime_error.
void write_metrics_file(const std::string& path, const RunMetrics& metrics);
//! Throws std::exception when the file cannot be read or parsed, or has no "entries".
RunMetrics read_metrics_file(const std::string& path);

}  // namespace stratadem
