#pragma once
//! \file breach.hpp  The breaching displacement of a fault-fold run (docs/metrics.md, "Breaching"): the
//! first slip at which the top pregrowth horizon is cut, with three guards against false positives: the
//! cover must be torn through its top `torn_depth_m` (every pregrowth layer whose top is less than that
//! below the top pregrowth horizon no longer joins its footwall end to its hanging-wall end in its contact
//! graph, Horizon::ends_apart: a layer draped
//! continuously over the fault, however steep, is not cut, and neither is a thin top layer cracked over
//! a continuous one), the top horizon must step by at least a minimum offset (half a layer by default),
//! and all of it must persist in the entries that follow (two by default, i.e. 50 m of slip at the 25 m
//! frame spacing). A transient or noisy step that comes and goes does not count either.
#include <limits>
#include <vector>

namespace stratadem {

//! The top pregrowth horizon at one entry (frames and snapshots in order of slip).
struct BreachSample {
    double slip_m = 0;
    bool snapshot = false;
    bool offset = false;        //!< the horizon is offset (jumped or disconnected, repro/horizons.hpp)
    bool disconnected = false;  //!< its contact graph has a second large component
    bool ends_apart = false;    //!< its contact graph no longer joins its two ends (Horizon::ends_apart)
    bool torn_through = false;  //!< it and every pregrowth layer whose top is within torn_depth_m below it
                                //!< have their ends apart (the caller applies BreachCriterion::torn_depth_m)
    double jump_m = 0;          //!< its largest step inside the fault window, m
};

struct BreachCriterion {
    double min_offset_m = 0;      //!< the step must be at least this (m); the analysis uses half a layer thickness
    double torn_depth_m = 200.0;  //!< m of cover the tear must reach down (see BreachSample::torn_through)
    int persist = 2;              //!< the evidence must also hold in the next `persist` entries (fewer at the end
                                  //!< of the run, but at least one when persist > 0)
};

struct BreachResult {
    static constexpr double none = std::numeric_limits<double>::quiet_NaN();
    int index = -1;                    //!< entry of the breach (-1: never)
    double slip_m = none;              //!< its slip
    double slip_snapshots_m = none;    //!< the first snapshot entry that is a confirmed breach
    double first_offset_m = none;      //!< the first entry with `offset` at all (the unguarded criterion)
    double split_slip_m = none;        //!< the first persistent contact-graph split (with or without a step)
    double untorn_step_slip_m = none;  //!< the first persistent offset with jump >= min_offset, torn or not
                                       //!< (the criterion before the tear guard, kept for comparison)
    double torn_top_slip_m = none;     //!< the same, with the top layer alone torn (the first tear guard)
    std::vector<bool> evidence;        //!< per entry: offset, torn_through and jump >= min_offset
};

//! Index of the first entry whose flag holds there and in each of the next `persist` entries (fewer at
//! the end of the run, but at least one must follow when persist > 0); -1: none.
int first_persistent(const std::vector<bool>& flag, int persist);

//! The evidence per entry, and the first entry whose evidence persists (see BreachCriterion).
BreachResult find_breach(const std::vector<BreachSample>& samples, const BreachCriterion& criterion);

}  // namespace stratadem
