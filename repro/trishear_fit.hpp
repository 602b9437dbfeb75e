#pragma once
//! \file trishear_fit.hpp  The trishear model (repro/trishear.hpp) fitted to the pregrowth horizons of a
//! fault-fold run, as a geologist fits it to a section: from the horizon traces of metrics.json (canonical
//! frame: hanging wall on the right, basement tip at (canonical_tip_x, 0)), at a target slip; the fits of a
//! run's target slips into its trishear.json (fit_run_trishear: what `stratadem trishear` and `stratadem
//! ensemble` both run), and that file's typed reader (read_trishear_file). The keys of trishear.json are
//! spelled once, in trishear_fit.cpp, for its writer and its reader. docs/trishear.md.
#include "repro/metrics_file.hpp"
#include "repro/trishear.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {

inline constexpr char trishear_file_name[] = "trishear.json";  //!< in the run directory (or --out)
//! m: a target slip at most this far beyond the slip of the run's last snapshot entry is fitted to that entry;
//! one farther is skipped (half the 25 m between two frames of a fault-fold run).
inline constexpr double trishear_target_reach_m = 12.5;
//! The target slips fitted by default (m): `stratadem trishear` without --at, and every ensemble member.
const std::vector<double>& default_trishear_slips();

struct TrishearFitSettings {
    bool fix_dip = false;                      //!< dip fixed to the basement fault's; else searched in 60–80°
    double step_m = 25.0;                      //!< restoration step during the search, m of slip
    std::size_t max_points_per_horizon = 120;  //!< each horizon subsampled evenly to at most this many points
};

//! One fit: the horizons it used, the inversion, and the horizons restored and modelled by the best fit.
struct TrishearFit {
    double target_slip_m = 0.0;
    double slip_m = 0.0;              //!< slip of the snapshot entry used (nearest the target)
    std::vector<int> layers;          //!< pregrowth layer of each horizon
    std::vector<TrishearPoints> dem;  //!< the DEM horizons (bin centre, smoothed height), canonical frame
    TrishearInversionOptions options;
    TrishearInversionResult result;
    std::vector<TrishearPoints> restored;         //!< dem restored by the best fit (step 1 m)
    std::vector<TrishearPoints> modelled;         //!< each restored horizon's line carried forward by the best fit
    std::array<Eigen::Vector2d, 2> zone_edges{};  //!< end points of the hanging- and footwall-side zone edges
                                                  //!< (from the final tip to the top of the section)
};

//! The search a DEM section gets: the final tip within the cover (x from the basement tip to its up-dip
//! projection at the top, ± 300 m; y from 0 to the cover's height), slip within ± 20 % of the run's, P/S 0–10,
//! apical angle 10–120°, the dip the basement's or 60–80°.
TrishearInversionOptions trishear_options_for(const RunGeometry& g, double slip_m, const TrishearFitSettings& s);

//! Fits the pregrowth horizons of the snapshot entry of `m` nearest `target_slip_m`. Throws
//! std::invalid_argument when no entry has horizon profiles or fewer than 2 horizons have 3 points.
TrishearFit fit_trishear(const RunMetrics& m, double target_slip_m, const TrishearFitSettings& s);

//! trishear.json's entry for one fit (docs/trishear.md).
nlohmann::json trishear_fit_json(const TrishearFit& f);
//! The whole of trishear.json (format "stratadem-trishear-1"): {"format", "run_dir", "fix_dip", "fits": [...]}.
nlohmann::json trishear_document(const std::string& run_dir, bool fix_dip, const std::vector<TrishearFit>& fits);

//! The target slips a run is fitted at. A "snapshot entry" is an entry with horizon profiles (fit_trishear's
//! candidates). Each target maps to the snapshot entry nearest it; a target more than trishear_target_reach_m
//! beyond the last snapshot entry's slip is skipped, and so is one whose entry has no slip (slip 0); a target
//! whose entry is that of an earlier target is fitted once, as the earlier one.
struct TrishearTargets {
    std::vector<double> fitted;                 //!< the targets to fit, in the order given, each its own entry
    std::vector<std::string> notes;             //!< one line per target skipped or merged, in the order given
    double last_snapshot_slip_m = metrics_nan;  //!< NaN when no entry has horizon profiles
};
TrishearTargets plan_trishear_targets(const RunMetrics& m, const std::vector<double>& targets);

//! What the caller must change (the run, its analysis, or the request): a missing run directory or
//! metrics.json, an unreadable metrics.json, a target slip not > 0, a step not in (0, 100] m, no target within
//! the run, too few usable horizons. `stratadem trishear` exits bad_input with it.
struct TrishearInputError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

//! The trishear fits of one run directory.
struct TrishearRunRequest {
    std::string run_dir;  //!< holds metrics.json (`stratadem analyse`)
    std::string out_dir;  //!< folder of trishear.json; "" = run_dir (created if missing)
    std::vector<double> at_slip_m = default_trishear_slips();
    TrishearFitSettings settings;
    std::function<void(const std::string&)> note;                    //!< each of plan_trishear_targets' notes
    std::function<void(const TrishearFit&, double seconds)> fitted;  //!< after each fit, with its wall time
};

struct TrishearRunResult {
    std::string path;  //!< of trishear.json
    std::vector<TrishearFit> fits;
};

//! Reads RUN_DIR/metrics.json, plans the target slips (plan_trishear_targets; its notes go to `note`), fits
//! each (fit_trishear) and writes OUT/trishear.json (trishear_document, indented by one space) atomically.
//! No figures (`stratadem trishear` draws them). Throws TrishearInputError (see there; nothing written), or
//! std::runtime_error when the folder or the file cannot be written.
TrishearRunResult fit_run_trishear(const TrishearRunRequest& request);

//! One fit of trishear.json, as its readers need it (ensembles: repro/ensemble.hpp).
struct TrishearFitSummary {
    double target_slip_m = metrics_nan;
    double slip_m = metrics_nan;                                               //!< of the snapshot entry fitted
    double ps = metrics_nan, apical_deg = metrics_nan, dip_deg = metrics_nan;  //!< the best fit
    double trishear_slip_m = metrics_nan;                                      //!< the best fit's slip
    double misfit_m = metrics_nan;                                             //!< its RMS restoration misfit
    TrishearRange ps_spread, apical_spread, dip_spread;                        //!< over the acceptable fits
};

//! The fits of a trishear.json document, in file order. A number it does not find (absent, null, not a
//! number) reads as NaN. Throws std::invalid_argument unless `j` is an object of format "stratadem-trishear-1"
//! with an array "fits".
std::vector<TrishearFitSummary> trishear_summaries_from_json(const nlohmann::json& j);
//! Throws std::exception when the file cannot be read or parsed, or is not a trishear.json.
std::vector<TrishearFitSummary> read_trishear_file(const std::string& path);

}  // namespace stratadem
