#pragma once
//! \file repose.hpp  Angle of repose (SCIENCE.md §6): a column of the lab material, its bonds and
//! contact cohesion c0 switched off (friction mu and ks kept), deposited against a smooth left wall on
//! a rough floor (a fixed row of the smallest
//! discs), collapses under gravity when its right side is released; once at rest, a line is fitted
//! to the free surface between the crest (above 80% of the pile height) and the toe (below 20%).
#include "core/spec/scene_spec.hpp"
#include "experiments/rocklab/tests.hpp"

#include <nlohmann/json.hpp>
#include <vector>

namespace stratadem {

struct ReposeResult {
    double angle_deg = 0;  //!< of the fitted surface line
    double fit_r2 = 0;
    int fit_points = 0;
    double pile_height = 0, runout = 0;  //!< m: highest disc top and farthest disc edge from the wall
    double settle_time = 0;              //!< s of model time
    double final_max_speed = 0;          //!< m/s
    bool at_rest = false;                //!< every element slower than lab.repose_max_speed
    int elements = 0;
    std::vector<double> surface_x, surface_y;  //!< the surface profile, m (columns 2 r_max wide)
};

ReposeResult lab_repose(const SceneSpec& spec, const LabProgress& progress);

//! Runs lab_repose on the scene's seed and returns its results as JSON.
nlohmann::json repose_json(const SceneSpec& spec, const LabProgress& progress);

}  // namespace stratadem
