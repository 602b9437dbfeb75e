#pragma once
//! \file trishear.hpp  The trishear kinematic model of fault-propagation folding (SCIENCE.md §7,
//! docs/trishear.md): the velocity field (Zehnder & Allmendinger 2000; linear, or with the velocity
//! exponent s ≥ 1, symmetric or asymmetric zone), forward deformation and restoration of points with RK4,
//! and the inversion of folded horizons (grid search, then NLopt refinement from several starts).
//!
//! Frames. *Section* coordinates (x, z) in m are those of horizons.hpp's canonical frame: the hanging wall
//! is on the right (+x), the fault dips at dip_deg towards +x, so the fault line through the tip T is
//! x(z) = T.x − (z − T.z) cot(dip). *Fault-tip* coordinates (x', y') have their origin at the current tip,
//! x' along the fault up-dip (the propagation direction), unit vector u = (−cos dip, sin dip), and y' normal
//! to it towards the hanging wall, n = (sin dip, cos dip): a point P has x' = (P − T)·u, y' = (P − T)·n
//! (hanging wall y' > 0). (u, n) is a left-handed pair: the section frame mirrored, which changes no area.
//!
//! Sense. The footwall is fixed. The hanging wall moves parallel to the fault at v0 per unit slip:
//! v0 = −1 (down-dip) for a normal fault, +1 (up-dip) for a reverse fault. The tip propagates up-dip, at
//! P/S metres per metre of slip, for either sense.
//!
//! Host-only, plain std::vector / Eigen types, single-threaded and deterministic.
#include "repro/horizons.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace stratadem {

//! A polyline of section points (x, z), m.
using TrishearPoints = std::vector<Eigen::Vector2d>;

//! One trishear model. Checked by validate_trishear (every function taking it calls that first).
struct TrishearParams {
    double tip_x = 0.0, tip_y = 0.0;  //!< m: the *initial* tip in the section frame (y is the height z)
    double dip_deg = 70.0;            //!< fault dip towards +x, (0, 90]; hanging wall on the right
    double apical_deg = 60.0;         //!< total apical angle ψ of the triangular zone, (0, 180)
    //! Fraction of ψ on the hanging-wall side of the fault line, (0, 1): the zone's boundaries make angles
    //! ψ_hw = hw_fraction ψ (hanging-wall side) and ψ_fw = (1 − hw_fraction) ψ (footwall side) with the
    //! fault line; each must be < 90°. 0.5 is the symmetric zone.
    double hw_fraction = 0.5;
    double ps = 1.0;        //!< propagation-to-slip ratio P/S >= 0
    double slip = 0.0;      //!< m, >= 0 (total slip magnitude; the sense is `normal`)
    double exponent = 1.0;  //!< velocity exponent s (= Z&A's concentration factor c) >= 1; 1 = linear
    bool normal = true;     //!< true: normal (hanging wall down-dip, v0 = −1); false: reverse (v0 = +1)
};

//! Throws std::invalid_argument naming the parameter and its value when one is out of its range.
void validate_trishear(const TrishearParams& p);

//! Up-dip unit vector u = (−cos dip, sin dip) of the fault-tip frame, in section coordinates.
Eigen::Vector2d trishear_up_dip(double dip_deg);
//! Unit normal n = (sin dip, cos dip) towards the hanging wall, in section coordinates.
Eigen::Vector2d trishear_hw_normal(double dip_deg);

//! Velocity per unit slip (v'_x, v'_y) at fault-tip coordinates (x, y) (x up-dip, y towards the hanging
//! wall), in the fault-tip frame, with the footwall fixed. The tip's own propagation is not included.
//! Behind the tip (x <= 0): (v0, 0) for y >= 0, (0, 0) for y < 0. Ahead of it: (v0, 0) above the
//! hanging-wall boundary y >= tan(ψ_hw) x, (0, 0) below the footwall boundary y <= −tan(ψ_fw) x, and the
//! trishear field in between (docs/trishear.md, trishear.cpp for the derivation).
Eigen::Vector2d trishear_velocity(const TrishearParams& p, double x, double y);

//! The tip after the whole slip: initial tip + P/S · slip · u.
Eigen::Vector2d trishear_final_tip(const TrishearParams& p);

//! Forward deformation: moves `points` (section coordinates) from the initial state through the whole slip,
//! the tip starting at (tip_x, tip_y). The slip is taken in increments of `step_m` (> 0) with one classical
//! RK4 step per increment in which the tip advances continuously with the slip; a point's entry into the
//! zone is found exactly (outside the zone the motion is rigid and integrated in closed form) and its
//! exit by root-finding on the RK4 step, so the kinks of the field at the zone boundaries cost no order.
//! `tolerance_m` > 0 subdivides each increment adaptively (step doubling) until the estimated local error
//! of every sub-step is below tolerance_m × (sub-step / step_m); 0 keeps one RK4 step per increment.
void trishear_forward(const TrishearParams& p, TrishearPoints& points, double step_m, double tolerance_m = 0.0);

//! Restoration: the inverse path, from the final state (tip at trishear_final_tip) back to the initial one,
//! with the same stepping as trishear_forward.
void trishear_backward(const TrishearParams& p, TrishearPoints& points, double step_m, double tolerance_m = 0.0);

//! Sum over the points of the squared perpendicular distance to their total-least-squares line (the
//! smaller eigenvalue of the scatter matrix); 0 for fewer than 3 points.
double tls_line_sum_squares(const TrishearPoints& points);

//! Restores every horizon with trishear_backward and returns the RMS, over all points of all horizons, of
//! the perpendicular distance of each restored point to its own horizon's total-least-squares line, m.
double trishear_restoration_misfit(const TrishearParams& p, const std::vector<TrishearPoints>& horizons, double step_m,
                                   double tolerance_m = 0.0);

//! One searched parameter: `nodes` grid nodes evenly from min to max (both included; grid step
//! (max − min) / (nodes − 1)). min == max fixes the parameter (nodes is then ignored); otherwise nodes >= 2
//! and the parameter is also free, within [min, max], in the refinement.
struct TrishearAxis {
    double min = 0.0, max = 0.0;
    int nodes = 1;
    static TrishearAxis fixed(double value) { return {value, value, 1}; }
    static TrishearAxis range(double lo, double hi, int n) { return {lo, hi, n}; }
    bool free() const { return max > min; }
};

//! Local optimiser of the refinement (both derivative-free and deterministic).
enum class TrishearOptimizer { bobyqa, nelder_mead };

struct TrishearInversionOptions {
    //! Tip position, m (section frame). Must be set (the defaults are NaN). By default the *final* (present)
    //! tip is searched, which the folded horizons constrain directly; the initial tip is then
    //! final − P/S · slip · u. tip_is_final = false searches the initial tip instead.
    TrishearAxis tip_x{metrics_nan, metrics_nan, 5};
    TrishearAxis tip_y{metrics_nan, metrics_nan, 5};
    bool tip_is_final = true;
    TrishearAxis dip_deg = TrishearAxis::fixed(70.0);
    TrishearAxis apical_deg = TrishearAxis::range(20.0, 120.0, 11);  //!< 10° grid steps
    TrishearAxis ps = TrishearAxis::range(0.0, 6.0, 13);             //!< 0.5 grid steps
    //! m. Must be set (default NaN): e.g. TrishearAxis::range(0.8 S, 1.2 S, 3) or fixed(S).
    TrishearAxis slip{metrics_nan, metrics_nan, 3};
    TrishearAxis hw_fraction = TrishearAxis::fixed(0.5);
    TrishearAxis exponent = TrishearAxis::fixed(1.0);
    bool normal = true;
    //! Restoration step during the inversion, m of slip (one RK4 step per increment, no subdivision).
    double step_m = 10.0;
    //! Horizons longer than this are subsampled evenly (by index, both ends kept) for the whole inversion;
    //! 0 uses every point. 500 keeps every bin of a 6 km section at paper resolution (2 R̄ = 12 m).
    std::size_t max_points_per_horizon = 500;
    // ---- refinement
    //! Nelder–Mead by default: on this piecewise-smooth objective (zone entries, fixed-step RK4) BOBYQA's
    //! quadratic models often stop early. BOBYQA needs two free parameters (else Nelder–Mead is used).
    TrishearOptimizer optimizer = TrishearOptimizer::nelder_mead;
    int starts = 5;          //!< refined grid points: the best grid local minima, then the best other nodes
    int restarts = 2;        //!< after a local run, up to this many fresh runs from its best point (while they improve)
    int max_evals = 800;     //!< per start, all its runs together
    double xtol = 1e-4;      //!< absolute, in units of each free parameter's [min, max] width
    double ftol_abs = 1e-6;  //!< m of misfit
    // ---- spread
    //! A sample (every grid node and every refinement evaluation) is "acceptable" when its misfit is
    //! <= best × (1 + spread_rel) + spread_abs; the spread is the range of each parameter over those.
    double spread_rel = 0.1;
    double spread_abs = 0.0;  //!< m
};

//! A range of one parameter.
struct TrishearRange {
    double min = metrics_nan, max = metrics_nan;
};

//! One refinement: where it started and where it stopped.
struct TrishearStart {
    TrishearParams start, refined;
    double start_misfit = 0.0, misfit = 0.0;  //!< m (RMS)
    int evaluations = 0;
    int nlopt_code = 0;  //!< nlopt::result, or 0 when nothing was free
};

struct TrishearInversionResult {
    TrishearParams best;                   //!< tip_x, tip_y: the initial tip (as in TrishearParams)
    Eigen::Vector2d best_final_tip{0, 0};  //!< trishear_final_tip(best)
    double misfit = 0.0;                   //!< m: RMS distance of the restored points to their lines
    std::size_t evaluations = 0;           //!< objective evaluations, grid and refinement
    std::size_t grid_evaluations = 0;
    std::vector<TrishearStart> starts;  //!< in the order refined (best grid start first)
    // ---- spread over the acceptable samples (see TrishearInversionOptions::spread_rel)
    double spread_threshold = 0.0;  //!< m
    std::size_t spread_samples = 0;
    //! tip_x/tip_y: of the searched tip (final when tip_is_final, else initial).
    TrishearRange tip_x, tip_y, dip_deg, apical_deg, ps, slip, hw_fraction, exponent;
};

//! Finds the trishear model that best restores every horizon to a straight line (objective:
//! trishear_restoration_misfit with options.step_m): a full grid over the axes (in the fixed order tip_x,
//! tip_y, dip, apical, P/S, slip, hw_fraction, exponent), then a bounded NLopt refinement over the free
//! axes from the best `starts` grid local minima. Deterministic. Throws std::invalid_argument for unset or
//! invalid axes, no horizon with at least 3 points, or a grid of more than 10^7 nodes.
TrishearInversionResult invert_trishear(const std::vector<TrishearPoints>& horizons,
                                        const TrishearInversionOptions& options);

//! Horizons read from a CSV file.
struct TrishearHorizonSet {
    std::vector<std::string> names;        //!< the `horizon` labels, in order of first appearance
    std::vector<TrishearPoints> horizons;  //!< the points of each, in file order
};

//! Reads lines "horizon,x,z" after the required header line `horizon,x,z` (case and surrounding spaces
//! ignored); blank lines and lines starting with '#' are skipped. Throws std::runtime_error naming the file
//! and line for a missing file, a missing or wrong header, a line without exactly three fields, an empty
//! label, or a coordinate that is not a finite number.
TrishearHorizonSet read_trishear_horizons_csv(const std::string& path);

//! The valid bins of a traced horizon as points (bin centre x, smoothed z; z_raw when `raw`); NaN bins dropped.
TrishearPoints horizon_points(const Horizon& h, bool raw = false);

}  // namespace stratadem
