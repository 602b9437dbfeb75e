#pragma once
//! \file render.hpp  `stratadem render RUN_DIR [--svg] [--broken-bonds] [--width PX]`: figures of
//! every snapshot of a run directory, RUN_DIR/figures/snap_NNNN.png (+ .svg).
#include <string>

namespace stratadem {

struct RenderCommandOptions {
    std::string run_dir;
    bool svg = false;
    bool broken_bonds = false;
    bool basement = true;  //!< draw the basement (kinematic) discs
    int width_px = 1600;
};

//! Renders RUN_DIR/snapshots/snap_*.h5 (in name order) to RUN_DIR/figures/snap_*.png, and .svg with `svg`,
//! printing each file written on stdout. All figures share one world window (the union of the snapshots'
//! extents), so they have the same size and scale and can be flipped through. Exit status: 0 done;
//! 2 bad input (missing run directory, no snapshots, an unreadable snapshot, a bad width), nothing written
//! for an unreadable snapshot; 1 a figure could not be written. Errors go to stderr.
int render_run_directory(const RenderCommandOptions& options);

} // namespace stratadem
