#pragma once
//! \file lab.hpp  `stratadem lab ucs|biaxial|repose|calibrate SCENE.toml [--set k=v]... [--seed S]
//! [--seeds N] [--out DIR] [--quiet]`: the virtual rock laboratory on the scene's [lab] table (docs/calibration.md).
//!
//! ucs       unconfined compression: stress-strain curve, Young's modulus (10-50% of peak), UCS, broken bonds
//! biaxial   the same with servo-controlled lateral walls at each lab.confining stress; Mohr-Coulomb fit
//! repose    angle of repose of a collapsed column of the material with its bonds switched off
//! calibrate search micro-parameters to hit --target key=value bulk values (mean over --seeds seeds)
//!
//! Writes DIR (default runs/lab-<scene name>-<test>; must not exist): results.json, curves/*.csv, figures/*.png
//! (scripts/plot_lab.py), log.txt, config.resolved.toml; calibrate also writes calibrated.toml, a [[material]]
//! block that scenes can `include`. Seeds S .. S+N-1 (S = scene.seed unless --seed). Exit status: done (0);
//! failed (1) a test failed (guard tripped, sample did not consolidate); bad_input (2); not_reached (4,
//! calibrate) the targets were not reached within --tolerance (the best point is still written).
#include "experiments/runtime/exit_status.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stratadem {

struct LabOptions {
    std::string test;  //!< ucs | biaxial | repose | calibrate
    std::string scene_file;
    std::vector<std::string> overrides;
    std::optional<std::uint64_t> seed;
    int seeds = 0;  //!< 0 = 1 for tests, 3 for calibrate
    std::string out;
    bool quiet = false;
    std::string command_line;
    // calibrate
    std::string material;              //!< "" = lab.material
    std::vector<std::string> targets;  //!< "E=1.15e9" (Pa), "ucs=23e6" (Pa), "phi=35" (degrees), "c=2.8e6" (Pa)
    std::vector<std::string> vary;  //!< micro-parameters to search; "" = one per target (E:kn, ucs:eps_b, phi:mu, c:c0)
    double tolerance = 0.03;        //!< relative error every target must reach
    int max_evals = 20;             //!< evaluations of the optimiser at most
};

ExitStatus lab_command(const LabOptions& o);

}  // namespace stratadem
