#pragma once
//! \file sample.hpp  The virtual laboratory's rock sample: a width x (aspect * width) block cut
//! from the experiments' packing generator (disc-by-disc deposition, radii of the resolution),
//! bonded by the material's rule, between four rigid walls that the tests drive. No gravity.
//!
//! Walls (and their bodies, same index): 0 bottom platen, 1 top platen, 2 left, 3 right. Compressive
//! stresses are positive.
#include "core/geometry/packing.hpp"
#include "core/spec/scene_spec.hpp"
#include "experiments/scenes/scene_builder.hpp"

#include <vector>

namespace stratadem {

enum LabWall { bottom_platen = 0, top_platen = 1, left_wall = 2, right_wall = 3 };

//! Sizes of the sample at the scene's resolution, m.
struct LabGeometry {
    double rmin = 0, rmax = 0, mean_radius = 0;
    double width = 0, height = 0;  //!< target sample size, m
    double bond_tolerance = 0;     //!< m
};

LabGeometry lab_geometry(const SceneSpec& spec);

//! The scene's pair-rule table with the cohesion c0 (a force per contact, given at paper
//! resolution) scaled with the radii, c0 ~ c * 2 r, as [fault_fold] does.
std::vector<PairRule> lab_pair_rules(const SceneSpec& spec);

//! A row of touching discs of radius r centred at y = -r, from x = r to `length`: the floor that
//! deposition builds on (and the repose test's rough base).
std::vector<Disc> floor_row(double length, double r);

//! A built sample: the scene (engine with the four walls) and where its faces started.
struct LabSample {
    Scene scene;
    int material = 0;
    int bonds = 0;
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  //!< wall positions at the start, m (the sample's faces)
    double width_for_stress = 0;            //!< m: face-to-face width; for a hex block the lattice's (2 r per column)
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
};

//! Cuts and bonds the sample of `spec.lab.material` for the scene's seed. `lateral_walls`: the left
//! and right walls touch the sample (biaxial test); otherwise they stand far off (free sides).
LabSample make_lab_sample(const SceneSpec& spec, bool lateral_walls);

}  // namespace stratadem
