#pragma once
//! \file fault_fold.hpp  The paper's experiment: a layered cover settled above a rigid basement
//! with a normal fault; the hanging wall slips down-dip while growth strata fill the accommodation.
//!
//! Geometry (hanging wall on the right; mirrored for the left): the cover fills [0, width] x
//! [0, height] above the basement top y = 0; the fault tip is at (tip_x, 0) and the fault dips at
//! `dip` towards the hanging wall. The footwall is fixed; the hanging-wall block and the right side
//! wall translate by s (cos dip, -sin dip). The basement is rows of kinematic discs bonded to the
//! lowest cover elements (the cover grips it); the side walls are smooth.
#include "core/io/checkpoint_io.hpp"
#include "core/spec/scene_spec.hpp"
#include "core/render/render.hpp"
#include "experiments/scenes/scene_builder.hpp"

namespace stratadem {

class RunDirectory;
struct Provenance;

//! Geometry of the section at resolution, in metres.
struct FaultFoldGeometry {
    double rmin = 0, rmax = 0, layer_thickness = 0, bond_tolerance = 0, growth_interval = 0;
    double tip_x = 0;
    double slip_dx = 0, slip_dy = 0;     //!< unit slip vector of the hanging wall
    int footwall = 0, hanging_wall = 1;  //!< body indices
    int basement_material = 0;           //!< index of the implicit "basement" material
};

FaultFoldGeometry fault_fold_geometry(const SceneSpec& spec);

//! The figure options of a fault-fold run's snapshots: the title's "name (resolution)" and the basement
//! fault trace (the footwall's fault face, from the fault tip down the dip for slip + 4 r_max), shown
//! when `fault_trace`; the sea level when `sea_level`.
RenderOptions fault_fold_figure_options(const SceneSpec& spec, bool fault_trace, bool sea_level);

//! Builds the pregrowth pack, basement and walls (not yet settled or bonded).
Scene build_fault_fold(const SceneSpec& spec);

//! Settles, bonds and faults the scene to the full slip, depositing growth strata; writes snapshots,
//! light frames and figures into the run directory, and restart checkpoints. With `resume` (a checkpoint
//! whose engine and run-directory state are already restored: restore_run()), continues from it.
//! Throws GuardError if the guard trips.
void run_fault_fold(Scene& scene, RunDirectory& dir, const Provenance& prov, bool quiet,
                    const Checkpoint* resume = nullptr);

}  // namespace stratadem
