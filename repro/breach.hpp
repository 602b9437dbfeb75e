#pragma once
//! \file breach.hpp  The breaching displacement of a fault-fold run (docs/metrics.md, "Breaching"): the
//! first slip at which the top pregrowth horizon is cut, with three guards against false positives: the
//! layer must be torn (its contact graph split into large pieces, so a layer draped continuously over the
//! fault, however steep, is not cut), the horizon must step by at least a minimum offset (half a layer by
//! default), and both must persist in the entries that follow (two by default, i.e. 50 m of slip at the
//! 25 m frame spacing). A transient or noisy step that comes and goes does not count either.
#include <limits>
#include <vector>

namespace stratadem {

//! The top pregrowth horizon at one entry (frames and snapshots in order of slip).
struct BreachSample {
    double slip_m = 0;
    bool snapshot = false;
    bool offset = false;        //!< the horizon is offset (jumped or disconnected, repro/horizons.hpp)
    bool disconnected = false;  //!< its contact graph has a second large component
    double jump_m = 0;          //!< its largest step inside the fault window, m
};

struct BreachCriterion {
    double min_offset_m = 0;  //!< the step must be at least this (m); the analysis uses half a layer thickness
    int persist = 2;          //!< the evidence must also hold in the next `persist` entries (fewer at the end
                              //!< of the run, but at least one when persist > 0)
};

struct BreachResult {
    static constexpr double none = std::numeric_limits<double>::quiet_NaN();
    int index = -1;                   //!< entry of the breach (-1: never)
    double slip_m = none;             //!< its slip
    double slip_snapshots_m = none;   //!< the first snapshot entry that is a confirmed breach
    double first_offset_m = none;     //!< the first entry with `offset` at all (the unguarded criterion)
    double split_slip_m = none;       //!< the first persistent contact-graph split (with or without a step)
    double untorn_step_slip_m = none; //!< the first persistent offset with jump >= min_offset, torn or not
                                      //!< (the criterion before the tear guard, kept for comparison)
    std::vector<bool> evidence;       //!< per entry: offset, disconnected and jump >= min_offset
};

//! The evidence per entry, and the first entry whose evidence persists (see BreachCriterion).
BreachResult find_breach(const std::vector<BreachSample>& samples, const BreachCriterion& criterion);

} // namespace stratadem
