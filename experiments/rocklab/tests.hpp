#pragma once
//! \file tests.hpp  The unconfined (UCS) and biaxial tests of a material at the scene's seed, and
//! the bulk properties they give (SCIENCE.md §6). Stresses compressive positive, Pa.
#include "core/lab/lab_fit.hpp"
#include "experiments/rocklab/loading.hpp"

#include <functional>
#include <vector>

namespace stratadem {

//! progress(line): a one-line report now and then (may be empty).
using LabProgress = std::function<void(const std::string&)>;

//! Unconfined compression of a fresh sample (free sides).
LoadTest lab_ucs(const SceneSpec& spec, const LabProgress& progress);

//! Biaxial tests at every lab.confining stress (0: the unconfined test), each on a fresh sample
//! cut with the same seed, and the Mohr-Coulomb fit of their peaks.
struct BiaxialSeries {
    std::vector<LoadTest> tests;
    MohrCoulombFit fit;
};
BiaxialSeries lab_biaxial(const SceneSpec& spec, const LabProgress& progress);

//! Bulk properties measured on one seed; `has_*` says which tests ran.
struct BulkProperties {
    bool has_ucs_test = false, has_biaxial = false;
    double young = 0, ucs = 0;         //!< Pa, from the unconfined test
    double phi_deg = 0, cohesion = 0;  //!< degrees, Pa, from the biaxial series
    double fit_r2 = 0;
    bool quasi_static = true;  //!< every test below lab.ke_ratio_max at its peak
};
//! Runs what the wanted properties need: E or ucs -> UCS test; phi or c -> biaxial series.
BulkProperties measure_bulk(const SceneSpec& spec, bool need_ucs_test, bool need_biaxial, const LabProgress& progress);

}  // namespace stratadem
