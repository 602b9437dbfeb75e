#pragma once
//! \file horizons.hpp  Stratigraphic horizons traced from particle output (SCIENCE.md §8, docs/metrics.md).
//!
//! Everything here works in the *canonical frame*: the hanging wall is on the right (+x), the basement
//! fault tip is at (tip_x, 0) and the fault dips at `dip_deg` towards +x. A run whose hanging wall is on the
//! left is mirrored first (mirror_frame_x). Host-only, plain std::vector types.
//!
//! A horizon is the top of one layer: the section is cut into bins of width w = 2 R̄ (R̄ = mean radius
//! of the free elements); in each bin the elements of the layer whose top y + r lies within `top_band` of the
//! highest top in that bin form the top row, and z_raw = median of their y + r. Bins with fewer than
//! `min_elements` elements of the layer are dropped (NaN). z = running median of z_raw over `smooth_bins`
//! bins, computed separately on each side of the fault once the horizon is offset.
#include "core/io/snapshot_io.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace stratadem {

inline constexpr double metrics_nan = std::numeric_limits<double>::quiet_NaN();

//! The basement fault in the canonical frame. The fault line is x(y) = tip_x - y cot(dip): for y <= 0 the
//! fixed footwall face of the basement (the "down-dip continuation" of the tip), for y > 0 its up-dip
//! projection into the cover. The hanging-wall cut-off of the basement top is at tip + slip (cos, -sin).
struct FaultTrace {
    double tip_x = 0.0;
    double dip_deg = 70.0;
    double slip = 0.0;            //!< current slip, m
    double x_at(double y) const;  //!< x of the fault line at height y
};

struct HorizonOptions {
    double bin_width = 0.0;           //!< m; <= 0: 2 x mean radius of the frame's free elements
    double origin = 0.0;              //!< bins are [origin + k w, origin + (k+1) w) for integer k
    int min_elements = 2;             //!< bins with fewer elements of the layer are dropped
    double top_band = 0.0;            //!< m; <= 0: w / 2 (one mean radius): the top row of a bin
    int smooth_bins = 5;              //!< running-median window, bins (odd)
    double offset_threshold = 0.0;    //!< m; <= 0: 2 w (= 2 (2 R̄)): a larger jump offsets the horizon
    double far_field = 1000.0;        //!< m from either end of the horizon: far field (regional height, dip)
    double window_dip_deg = 45.0;     //!< the fault window reaches up-dip to the line through the tip at this dip
    int window_margin_bins = 3;       //!< ... widened by this many bins on both sides
    double contact_tolerance = 0.5;   //!< elements are linked when d < (1 + tol)(r_i + r_j)
    double component_fraction = 0.2;  //!< a 2nd connected component with at least this fraction of the
    int component_min = 3;            //!< layer's elements (and at least component_min) offsets it
    double sliver_coverage = 0.5;     //!< a pregrowth layer with valid bins over less than this fraction of the
                                      //!< section (e.g. the partial top layer) is merged into the layer below
};

//! One traced horizon (the top of one layer, or a package surface) on a regular bin grid.
struct Horizon {
    int layer = -1;           //!< layer id whose top this is; -1 for a package surface
    std::vector<int> merged;  //!< sliver layers above it whose elements were merged into it (pregrowth only)
    int package = 0;          //!< package of its elements (the highest package for a package surface)
    double bin_width = 0.0;
    std::vector<double> x;       //!< bin centres, ascending, spaced bin_width
    std::vector<int> count;      //!< elements of the layer in each bin
    std::vector<double> z_raw;   //!< median top-row y + r; NaN for a dropped bin
    std::vector<double> z;       //!< smoothed; NaN where z_raw is NaN
    double z_ref = metrics_nan;  //!< regional height: median z over the footwall far field (hanging wall if empty)
    // ---- fault and offset
    int split = 0;                 //!< first hanging-wall bin; bins [0, split) are footwall
    double split_x = metrics_nan;  //!< x of the fault on this horizon (boundary between bins split-1 and split)
    double jump = 0.0;             //!< largest |dz| between consecutive valid bins inside the fault window, m
    double jump_x = metrics_nan;   //!< where it is
    double window_x0 = metrics_nan, window_x1 = metrics_nan;  //!< the fault window searched
    bool jumped = false;                                      //!< jump > offset threshold
    int components = 0;         //!< connected components of the layer's elements (0: not evaluated)
    bool disconnected = false;  //!< a second large component exists (see HorizonOptions)
    //! The layer no longer joins its two ends (extract_horizons only): the connected component holding
    //! most of its elements within `far_field` of its footwall-most element is not the one holding most
    //! within far_field of its hanging-wall-most element. Unlike `disconnected` it does not need two
    //! pieces of 20 %: a layer cut at the fault and cracked again on the crest is still apart.
    bool ends_apart = false;
    bool offset = false;              //!< jumped || disconnected: the fault cuts this horizon
    double z_fault_fw = metrics_nan;  //!< smoothed footwall z next to the fault (the last valid FW bin)
    double z_fault_hw = metrics_nan;  //!< smoothed hanging-wall z next to the fault (the first valid HW bin)

    std::size_t size() const { return x.size(); }
    bool valid(std::size_t i) const { return z[i] == z[i]; }
    //! 0 footwall, 1 hanging wall.
    int side(std::size_t i) const { return static_cast<int>(i) >= split ? 1 : 0; }
};

//! Mean radius of the free (body < 0) elements; 0 if there are none.
double mean_free_radius(const Frame& frame);

//! x -> 2 * centre - x for every particle (a left-hand hanging wall becomes a right-hand one).
void mirror_frame_x(Frame& frame, double centre);

//! NaN-aware running median over `window` bins: centred, and symmetric (shrunk to the distance to the
//! nearest end, so the end bins keep their value); bins before and after `barrier` never mix (barrier <= 0
//! or >= size means none) and the barrier counts as an end. NaN bins are skipped; a NaN bin stays NaN.
std::vector<double> running_median(const std::vector<double>& v, int window, int barrier = 0);

//! Median of the finite values (NaN if none). `v` is taken by value (partially sorted).
double median_of(std::vector<double> v);

//! Turns binned raw heights (h.x, h.z_raw set, h.count optional) into a finished horizon: first-pass
//! smoothing over the whole horizon, regional height, the fault window and its largest jump, the split
//! (at the largest jump when the horizon is offset or `h.disconnected`, else at the fault line's x at z_ref),
//! final smoothing per side when offset.
void finish_horizon(Horizon& h, const FaultTrace& fault, const HorizonOptions& options);

//! Builds and finishes a horizon from bin centres and raw heights (for synthetic profiles and tests).
Horizon make_horizon(const std::vector<double>& x, const std::vector<double>& z_raw, const FaultTrace& fault,
                     const HorizonOptions& options);

//! The bin width the options give for `frame` (bin_width, or 2 R̄).
double horizon_bin_width(const Frame& frame, const HorizonOptions& options);

//! The top of every layer present among the free elements (ascending layer id), with the
//! connected-component test on each layer's contact graph. A pregrowth sliver layer (valid bins over less
//! than sliver_coverage of the section) is merged into the nearest lower pregrowth layer (into the one
//! above if it is the lowest) and gets no horizon of its own. Throws std::invalid_argument for inconsistent
//! frame vectors or a frame without free elements.
std::vector<Horizon> extract_horizons(const Frame& frame, const FaultTrace& fault, const HorizonOptions& options);

//! The top surface of all free elements with package <= max_package (for package thicknesses). Bins
//! without such elements are NaN. No component test.
Horizon package_surface(const Frame& frame, int max_package, const FaultTrace& fault, const HorizonOptions& options);

//! Component label (0, 1, ...) of each of `members` (indices into x, y, r) in their contact graph:
//! a and b touch when their distance < (1 + tol)(r_a + r_b).
std::vector<int> contact_labels(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& r, const std::vector<int>& members, double tolerance);

}  // namespace stratadem
