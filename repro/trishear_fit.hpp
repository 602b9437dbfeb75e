#pragma once
//! \file trishear_fit.hpp  The trishear model (repro/trishear.hpp) fitted to the pregrowth horizons of a
//! fault-fold run, as a geologist fits it to a section: from the horizon traces of metrics.json (canonical
//! frame: hanging wall on the right, basement tip at (canonical_tip_x, 0)), at a target slip. docs/trishear.md.
#include "repro/metrics_file.hpp"
#include "repro/trishear.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace stratadem {

struct TrishearFitSettings {
    bool fix_dip = false;                      //!< dip fixed to the basement fault's; else searched in 60–80°
    double step_m = 25.0;                      //!< restoration step during the search, m of slip
    std::size_t max_points_per_horizon = 120;  //!< each horizon subsampled evenly to at most this many points
};

//! One fit: the horizons it used, the inversion, and the horizons restored and modelled by the best fit.
struct TrishearFit {
    double target_slip_m = 0.0;
    double slip_m = 0.0;             //!< slip of the snapshot entry used (nearest the target)
    std::vector<int> layers;         //!< pregrowth layer of each horizon
    std::vector<TrishearPoints> dem; //!< the DEM horizons (bin centre, smoothed height), canonical frame
    TrishearInversionOptions options;
    TrishearInversionResult result;
    std::vector<TrishearPoints> restored;  //!< dem restored by the best fit (step 1 m)
    std::vector<TrishearPoints> modelled;  //!< each restored horizon's line carried forward by the best fit
    std::array<Eigen::Vector2d, 2> zone_edges{};  //!< end points of the hanging- and footwall-side zone edges
                                                  //!< (from the final tip to the top of the section)
};

//! The search a DEM section gets: the final tip within the cover (x from the basement tip to its up-dip
//! projection at the top, ± 300 m; y from 0 to the cover's height), slip within ± 20 % of the run's, P/S 0–6,
//! apical angle 20–120°, the dip the basement's or 60–80°.
TrishearInversionOptions trishear_options_for(const RunGeometry& g, double slip_m, const TrishearFitSettings& s);

//! Fits the pregrowth horizons of the snapshot entry of `m` nearest `target_slip_m`. Throws
//! std::invalid_argument when no entry has horizon profiles or fewer than 2 horizons have 3 points.
TrishearFit fit_trishear(const RunMetrics& m, double target_slip_m, const TrishearFitSettings& s);

//! trishear.json's entry for one fit (docs/trishear.md).
nlohmann::json trishear_fit_json(const TrishearFit& f);

}  // namespace stratadem
