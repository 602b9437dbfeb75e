#pragma once
//! \file render.hpp  `stratadem render RUN_DIR [--svg] [--broken-bonds] [--width PX]`: figures of
//! every snapshot of a run directory, RUN_DIR/figures/snap_NNNN.png (+ .svg).
#include "experiments/runtime/exit_status.hpp"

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
//! extents), so they have the same size and scale and can be flipped through. Exit status: done (0);
//! bad_input (2: missing run directory, no snapshots, an unreadable snapshot, a bad width), nothing written
//! for an unreadable snapshot; failed (1) a figure could not be written. Errors go to stderr.
ExitStatus render_run_directory(const RenderCommandOptions& options);

}  // namespace stratadem
