#pragma once
//! \file metrics.hpp  Structural metrics of traced horizons and particle strain (SCIENCE.md §8; every
//! definition is spelled out in docs/metrics.md). Canonical frame: hanging wall on the right (+x).
//! Angles in degrees, lengths in metres. NaN marks "undefined" (e.g. no monocline, no growth package).
#include "repro/bond_band.hpp"
#include "repro/horizons.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

struct MetricOptions {
    double threshold_deg = 3.0;                     //!< θ_t: a bin belongs to a fold zone when |θ - θ_r| > θ_t
    std::vector<double> sensitivity_deg{2.0, 5.0};  //!< extra thresholds for the width (sensitivity check)
    int dip_half_bins = 2;  //!< h: dips from centred differences over 2h bins (4 x 2R̄ ≈ 88 m at paper resolution)
    double far_field = 1000.0;         //!< m from either end of the section: regional dip windows
    int bridge_bins = 1;               //!< gaps of up to this many bins do not break a zone
    double growth_far_field = 1500.0;  //!< m: growth T_ff from hanging-wall bins beyond this from the fault
    double growth_window = 1500.0;     //!< m: fold zone / EI windows on each side of the fault
    //! m: a package base's own offset locates the fault for the growth metrics only within this distance of
    //! the fault trace at the top of the pregrowth; farther, it is a step in patchy footwall growth
    double growth_fault_reach = 500.0;
    double fault_dip_reach = 500.0;  //!< m: hanging-wall window of the bed dip at the fault
    //! m: the broken-bond band reaches the surface with a bond of the top pregrowth horizon at most this
    //! far below its surface (<= 0: anywhere in it); the analysis uses half a layer thickness
    double bond_band_surface_depth = 0.0;
};

//! θ_i = atan((z_{i+h} - z_{i-h}) / (x_{i+h} - x_{i-h})) in degrees (h = half_bins >= 1); NaN unless bins i,
//! i-h, i+h are valid and, for an offset horizon, on the same side of the fault. Positive = rising to the right.
std::vector<double> horizon_dips_deg(const Horizon& h, int half_bins);

//! κ_i = z'' / (1 + z'^2)^{3/2} (1/m) from the differences z_{i-h}, z_i, z_{i+h}; same validity rule.
//! Positive = concave up (synclinal), negative = convex up (anticlinal).
std::vector<double> horizon_curvature(const Horizon& h, int half_bins);

//! A contiguous run of bins [first, last] (indices), with its horizontal extent.
struct Zone {
    int first = -1, last = -1;
    double x0 = metrics_nan, x1 = metrics_nan;  //!< outer bin edges
    bool empty() const { return first < 0; }
    double width() const { return empty() ? 0.0 : x1 - x0; }
};

//! Least-squares fit of z(x) = a + b (x - x_mid) - (A / 2) tanh((x - x_c) / w) to the valid smoothed bins
//! of a horizon (x_c on the bins outside the far fields, w from half a bin to 3 km: a coarse grid search,
//! then a finer one around the best; a, b, A are linear). A > 0: down towards +x (the hanging wall).
//! The fit's limb dip is max |atan z' - atan b| = |atan(b - A / (2 w)) - atan b| and its widths the
//! extents where |atan z' - atan b| > threshold, from the analytic profile: a noise-robust counterpart
//! of the zone widths (which fragment where the local dip noise is comparable to θ_t).
struct TanhFit {
    bool ok = false;
    double x_c = metrics_nan, w = metrics_nan, amplitude = metrics_nan, slope = metrics_nan, rms = metrics_nan;
    double limb_dip_deg = metrics_nan;
    std::vector<std::pair<double, double>> widths;  //!< (threshold, width), as HorizonMetrics::widths
    double width_m = metrics_nan;                   //!< at threshold_deg
    bool significant = false;  //!< A > max(3 rms, bin width) (down towards the hanging wall), 2 w narrower than
                               //!< the fold zone (section minus both far fields), >= 8 valid bins
};
TanhFit fit_tanh_monocline(const Horizon& h, const MetricOptions& options);

//! Width of the zone where |atan(b - k sech^2((x - x_c)/w)) - atan b| > threshold (k = A / (2 w)).
double tanh_zone_width(double amplitude, double w, double slope, double threshold_deg);

struct HorizonMetrics {
    int layer = -1, package = 0;
    double z_ref = metrics_nan;                     //!< regional (footwall far-field) height
    double regional_dip_deg = metrics_nan;          //!< θ_r: median θ over both far fields
    double limb_dip_max_deg = metrics_nan;          //!< max |θ - θ_r| over the fold zone (outside the far fields)
    double limb_dip_p95_deg = metrics_nan;          //!< 95th percentile of |θ - θ_r| over the fold zone
    double limb_dip_mean_deg = metrics_nan;         //!< mean |θ - θ_r| over the monocline zone (NaN if none)
    double limb_x = metrics_nan;                    //!< x of the max
    Zone monocline;                                 //!< the fold zone at threshold_deg
    double width_m = 0.0;                           //!< monocline.width()
    std::vector<std::pair<double, double>> widths;  //!< (threshold, width) for threshold_deg and sensitivity_deg
    bool offset = false;
    double jump_m = 0.0, split_x = metrics_nan;
    double throw_m = metrics_nan;            //!< z_fault_fw - z_fault_hw when offset
    double syncline_width_m = metrics_nan;   //!< hanging-wall syncline at the fault (offset horizons only)
    double anticline_width_m = metrics_nan;  //!< footwall anticline at the fault (offset horizons only)
    TanhFit fit;                             //!< tanh model (continuous horizons only; ok = false when offset)
    //! Bed dip at the fault (set by frame_metrics, see hw_fault_dip_deg): positive = the hanging-wall bed
    //! rises towards the fault (upturn), negative = it turns down to the fault. NaN when not measured.
    double hw_fault_dip_deg = metrics_nan;
    std::vector<double> dip_deg, curvature;  //!< per bin
};

//! The fold zone of a horizon at threshold `threshold_deg` (see docs/metrics.md): for a continuous
//! horizon the contiguous run of |θ - θ_r| > θ_t containing the fold-zone maximum; for an offset one the
//! runs touching the fault on either side, joined across it. Empty when nothing exceeds the threshold.
Zone monocline_zone(const Horizon& h, const std::vector<double>& dip_deg, double regional_deg, double threshold_deg,
                    const MetricOptions& options);

HorizonMetrics horizon_metrics(const Horizon& h, const MetricOptions& options);

//! The hanging-wall bed dip at the fault: the mean of θ_r − θ over the bins with a dip whose centres lie
//! in (fault_x, fault_x + reach] (positive: the bed rises towards the fault, an upturn; negative: it
//! turns down to the fault). NaN when there is no such bin or no regional dip.
double hw_fault_dip_deg(const Horizon& h, const HorizonMetrics& m, double fault_x, double reach);

//! Least-squares line y = intercept + slope x over the pairs where both are finite (NaN if < 2 or x constant).
struct LineFit {
    int n = 0;
    double slope = metrics_nan, intercept = metrics_nan, r = metrics_nan;  //!< r: Pearson correlation
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

//! Least-squares line width = intercept + slope * height over horizons with a monocline (width > 0).
struct WideningFit {
    int n = 0;
    double slope = metrics_nan, intercept = metrics_nan, r = metrics_nan;  //!< slope in m of width per m of height
    bool widens_upward = false;                                            //!< n >= 3 and slope > 0
};
WideningFit fit_widening(const std::vector<double>& heights, const std::vector<double>& widths);

//! Thickness of a package between two package surfaces on the same bin grid.
struct GrowthMetrics {
    int package = 0;
    double fault_x = metrics_nan;       //!< fault position used (the base surface's split_x, see growth_metrics)
    bool fault_from_pregrowth = false;  //!< fault_x is the pregrowth's fault trace, not the base's own split
    double t_ff = metrics_nan;          //!< median T over hanging-wall bins > growth_far_field from the fault
    double t_min = metrics_nan, t_max = metrics_nan;  //!< over the fold: fault_x < x <= fault_x + growth_window
    double t_min_ratio = metrics_nan, t_max_ratio = metrics_nan;  //!< T_min / T_ff, T_max / T_ff
    double t_hw = metrics_nan, t_fw = metrics_nan;  //!< medians over (fault, fault + window], [fault - window, fault)
    double expansion_index = metrics_nan;           //!< T_HW / T_FW (NaN when T_FW <= 0)
    std::vector<double> thickness;                  //!< per bin (NaN where either surface is missing)
};
//! Thickness T = top - base of one package. The fault is at base.split_x, unless the base is offset at a
//! jump farther than options.growth_fault_reach from pregrowth_fault_x (the split_x of the top pregrowth
//! horizon; NaN: none): then at pregrowth_fault_x.
GrowthMetrics growth_metrics(int package, const Horizon& base, const Horizon& top, const MetricOptions& options,
                             double pregrowth_fault_x = metrics_nan);

// ---- strain from particle displacements -------------------------------------------------------------

//! Lagrangian finite-strain measures of a displacement gradient e (u = t + e X), F = I + e, C = FᵀF.
struct StrainMeasures {
    double lambda1 = metrics_nan, lambda2 = metrics_nan;  //!< quadratic elongations (eigenvalues of C), λ1 >= λ2
    double e1 = metrics_nan, e2 = metrics_nan;            //!< principal elongations √λ - 1
    double gamma_max = metrics_nan;                       //!< Ramsay max shear strain (λ1 - λ2) / (2 √(λ1 λ2))
    double dilatation = metrics_nan;                      //!< (1 + e1)(1 + e2) - 1 = det F - 1
    double rotation_deg = metrics_nan;  //!< rigid rotation of the polar decomposition, counter-clockwise
};
StrainMeasures strain_measures(double e11, double e12, double e21, double e22);

//! Least-squares fit of u_i = t + e (X_i - X_c) to n >= 3 non-collinear points. Returns false (and leaves
//! the outputs) when the points are degenerate. e is row-major: e11 = du_x/dX, e12 = du_x/dY, ...
bool fit_displacement_gradient(const std::vector<double>& X, const std::vector<double>& Y,
                               const std::vector<double>& ux, const std::vector<double>& uy, double e[4], double t[2]);

struct StrainOptions {
    double radius = 0.0;     //!< neighbour search radius, m; <= 0: 4 R̄ (two mean diameters)
    int min_neighbours = 6;  //!< fewer neighbours within the radius: strain undefined (NaN)
};

//! Per particle present and free in both frames (matched by id): the strain of the displacement between
//! `from` and `to`, fitted over the particle and its neighbours within the radius in `from`.
struct StrainField {
    double radius = 0.0;  //!< search radius used
    std::vector<std::int64_t> id;
    std::vector<double> x0, y0, x, y, r;  //!< positions in `from`, in `to`; radius
    std::vector<double> gamma, dilatation;
    std::vector<int> neighbours;
};
StrainField particle_strain(const Frame& from, const Frame& to, const StrainOptions& options);

//! The fault tip from incremental strain (SCIENCE.md §8 (a)): particles with γ above
//! max(gamma_min, median_factor × median γ), linked when their centres (at `to` positions) are closer
//! than the strain fit radius (4 R̄ by default: a band may skip one element); the band is every
//! component with a particle within 4 R̄ of the basement fault between the tip and the hanging-wall
//! cut-off; the tip is the band's highest point (y + r). Noisy at coarse resolution: a cross-check only.
struct StrainTip {
    bool found = false;
    double x = metrics_nan, y = metrics_nan;
    double threshold = metrics_nan;
    int band_size = 0;
};
StrainTip strain_fault_tip(const StrainField& field, const FaultTrace& fault, double gamma_min = 0.1,
                           double median_factor = 5.0);

// ---- everything for one frame -----------------------------------------------------------------------

struct FrameMetrics {
    double slip = 0.0;
    std::vector<Horizon> horizons;        //!< every layer top, ascending layer id
    std::vector<HorizonMetrics> metrics;  //!< one per horizon
    int top_pregrowth = -1;               //!< index into horizons of the top pregrowth layer (-1: none)
    bool top_pregrowth_offset = false;    //!< breached
    //! Fault tip from horizon continuity: regional height z_ref of the highest pregrowth horizon
    //! such that it and every pregrowth horizon below it are offset (0 = at the basement: none offset).
    double tip_height = 0.0;
    int tip_layer = -1;                  //!< its layer (-1: none)
    double highest_offset_height = 0.0;  //!< the same for the highest offset pregrowth horizon, contiguous or not
    int highest_offset_layer = -1;
    int highest_offset_growth_layer = -1;
    WideningFit widening;      //!< zone widths of the pregrowth horizons with a monocline
    WideningFit widening_fit;  //!< tanh-fit widths of the continuous pregrowth horizons (significant fits)
    double max_syncline_width_m = metrics_nan, max_anticline_width_m = metrics_nan;  //!< over pregrowth
    std::vector<Horizon> package_surfaces;  //!< surfaces of packages <= 0, 1, 2 ... present
    std::vector<GrowthMetrics> growth;      //!< one per growth package present (1, 2, ...)
    std::vector<LayerBonds> bonds;  //!< one per horizon: its own bonds, broken, in the band (repro/bond_band.hpp)
    BondBand bond_band;             //!< the broken-bond band from the basement fault
};

//! Horizons and all metrics of one frame (already in the canonical frame).
FrameMetrics frame_metrics(const Frame& frame, const FaultTrace& fault, const HorizonOptions& horizon_options,
                           const MetricOptions& options);

}  // namespace stratadem
