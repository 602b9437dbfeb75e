#pragma once
//! \file cover_faults.hpp  The faults of the pregrowth cover from its incremental strain (docs/metrics.md,
//! "Cover faults"): the strained runs of each horizontal slab of the section linked upward, slab by slab, into
//! traces; each trace's dip, sense (synthetic: dipping towards the hanging wall like the basement fault;
//! antithetic: towards the footwall) and depth below the top of the cover. Canonical frame (hanging wall on
//! the right, +x). Host only.
#include "repro/metrics.hpp"

#include <vector>

namespace stratadem {

enum class FaultSense { synthetic, antithetic };

const char* fault_sense_name(FaultSense s);

struct CoverFaultOptions {
    //! m: width of the slabs' bins and height of the slabs; <= 0: max(25 m, R̄) and twice that. A cell's γ is the
    //! mean over the particles of it and its 8 neighbours (75 m x 150 m at medium and paper resolution), so a
    //! patchy band reads as one; a cell without a particle of its own has none
    double bin_width = 0.0, slab_height = 0.0;
    //! a bin is strained when the mean γ of its particles exceeds max(gamma_min, median_factor x median γ), the
    //! strain tip's threshold (repro/metrics.hpp)
    double gamma_min = 0.1, median_factor = 5.0;
    //! m: a run of strained bins wider than this is distributed shear (a layer-parallel zone, a
    //! collapsing crest), not the cut of a fault (or of a fault zone) through the slab
    double max_run_width = 500.0;
    double min_dip_deg = 30.0;          //!< runs of consecutive slabs join a trace when its dip between them is steeper
    int max_gap_slabs = 3;              //!< slabs a trace may skip without a strained run
    double min_height = 300.0;          //!< m: least vertical extent of a trace that counts as a fault
    double near_surface_depth = 500.0;  //!< m below the top of the cover: a trace's near-surface part
};

struct CoverFaultTrace {
    std::vector<double> x, y;  //!< m: centre of its run in each slab it crosses (γ-weighted), from the bottom up
    double y_bottom = metrics_nan, y_top = metrics_nan, x_top = metrics_nan;  //!< m: lowest, highest point
    //! degrees in [0, 90]: the dip of the total-least-squares line through all its points
    double dip_deg = metrics_nan;
    FaultSense sense = FaultSense::synthetic;   //!< synthetic: the line descends towards +x (the hanging wall)
    double near_surface_dip_deg = metrics_nan;  //!< the same over its points within near_surface_depth of the
                                                //!< cover's top (NaN: fewer than 3)
    //! the cover's top at x_top - y_top: the lowest of the highest element edges of the bins within two bins of
    //! x_top (at a fault scarp, the hanging wall's top)
    double top_depth_m = metrics_nan;
    double strain = 0.0;  //!< m: Σ over its runs of γ x run width: how much the trace carries
};

struct CoverFaults {
    double threshold = metrics_nan, slab_height = 0.0, bin_width = 0.0, max_run_width = 0.0;
    int wide_runs = 0;                    //!< runs left out as wider than max_run_width
    std::vector<CoverFaultTrace> traces;  //!< at least min_height tall, the one carrying most strain first
};

//! Throws std::invalid_argument naming the ranges when `options` are out of them.
void check_cover_fault_options(const CoverFaultOptions& options);

//! The faults of `field` (its particles at their `to` positions, γ from repro/metrics.hpp's
//! particle_strain; NaN γ ignored). Throws std::invalid_argument for options out of range.
CoverFaults cover_fault_traces(const StrainField& field, const CoverFaultOptions& options);

}  // namespace stratadem
