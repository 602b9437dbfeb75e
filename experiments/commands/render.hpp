#pragma once
//! \file render.hpp  `stratadem render RUN_DIR [--out DIR] [--svg] [--broken-bonds] [--sea-level]
//! [--fault-trace] [--no-legend] [--width PX]`: figures of every snapshot of a run directory,
//! RUN_DIR/figures/snap_NNNN.png (+ .svg) or DIR/snap_NNNN.png.
#include "experiments/runtime/exit_status.hpp"

#include <string>

namespace stratadem {

struct RenderCommandOptions {
    std::string run_dir;
    std::string out;           //!< folder of the figures ("" = RUN_DIR/figures); created if missing
    bool sea_level = false;    //!< draw the sea level (fault-fold runs)
    bool fault_trace = false;  //!< draw the basement fault trace (fault-fold runs)
    bool legend = true;
    bool svg = false;
    bool broken_bonds = false;
    bool basement = true;  //!< draw the basement (kinematic) discs
    int width_px = 1600;
};

//! Renders RUN_DIR/snapshots/snap_*.h5 (in name order) to OUT/snap_*.png (OUT = `out`, or RUN_DIR/figures),
//! and .svg with `svg`, titled with the scene's name (and resolution) from the snapshots' provenance,
//! printing each file written on stdout. All figures share one world window (the union of the snapshots'
//! extents), so they have the same size and scale and can be flipped through. Exit status: done (0);
//! bad_input (2: missing run directory, no snapshots, an unreadable snapshot, a bad width), nothing written
//! for an unreadable snapshot; failed (1) a figure could not be written. Errors go to stderr.
ExitStatus render_run_directory(const RenderCommandOptions& options);

}  // namespace stratadem
