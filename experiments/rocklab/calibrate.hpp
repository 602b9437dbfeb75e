#pragma once
//! \file calibrate.hpp  `stratadem lab calibrate`: searches a material's micro-parameters so that the
//! mean over packing seeds of its measured bulk properties hits the targets (docs/calibration.md).
//!
//! Targets: E (Pa, UCS-test modulus), ucs (Pa), phi (degrees) and c (Pa, Mohr-Coulomb fit of the biaxial
//! series). By default each target moves one micro-parameter: E -> kn (ks follows in proportion),
//! ucs -> eps_b, phi -> mu, c -> c0; --vary names others. The search:
//!  1. measure at the scene's values;
//!  2. a scaling step from exact or near-exact laws of the contact model: E is proportional to kn
//!     (linear springs, the same packing), and a bond's tensile strength kn eps_b (r_i + r_j) sets the
//!     UCS, so eps_b *= (ucs target / ucs) / (kn factor) (or by c / c target when c is the strength
//!     target and c0 is not searched); c0 *= c target / c;
//!  3. NLopt's Nelder-Mead (LN_NELDERMEAD) on the logarithms of the parameters, minimising the sum of
//!     squared relative errors, stopping once every target is within --tolerance or after --max-evals
//!     evaluations. Each evaluation runs the needed tests on every seed (deterministic for a seed set).
#include "experiments/rocklab/tests.hpp"
#include "experiments/runtime/exit_status.hpp"

#include <nlohmann/json.hpp>

namespace stratadem {

class RunDirectory;

//! What to calibrate (`stratadem lab calibrate`'s options, without the CLI).
struct CalibrationRequest {
    std::vector<std::string> targets;  //!< "E=1.15e9" (Pa), "ucs=23e6" (Pa), "phi=35" (degrees), "c=2.8e6" (Pa)
    std::vector<std::string>
        vary;                  //!< micro-parameters to search; empty = one per target (E:kn, ucs:eps_b, phi:mu, c:c0)
    double tolerance = 0.03;   //!< relative error every target must reach
    int max_evals = 20;        //!< evaluations of the optimiser at most
    int seeds = 3;             //!< packing seeds each evaluation averages over
    std::string command_line;  //!< written into calibrated.toml's header
};

//! Refuses (ConfigError) malformed --target / --vary values, unknown keys, or a parameter the
//! material cannot use.
void check_calibration_request(const SceneSpec& spec, const CalibrationRequest& o);

//! Runs the search; writes calibrated.toml into dir; fills `results`. Returns done when every target is
//! within the tolerance, not_reached otherwise.
ExitStatus run_calibration(const SceneSpec& spec, const CalibrationRequest& o, RunDirectory& dir,
                           const LabProgress& progress, nlohmann::json& results);

}  // namespace stratadem
