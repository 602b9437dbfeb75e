#pragma once
//! \file loading.hpp  Loading a lab sample between rigid platens at a constant strain rate (with
//! a ramp), with free sides (unconfined) or with the lateral walls servo-controlled to a constant
//! confining stress (biaxial), recording the stress-strain curve. SCIENCE.md §6.
#include "core/lab/lab_fit.hpp"
#include "experiments/rocklab/sample.hpp"

#include <functional>
#include <string>
#include <vector>

namespace stratadem {

//! One row of a curve. Stresses compressive positive, Pa; strains shortening positive.
struct LoadRow {
    long step = 0;               //!< steps since the axial loading began
    double axial_strain = 0;     //!< shortening of the gauge length (gauge.hpp) / its initial value
    double platen_strain = 0;    //!< (h0 - h) / h0 of the platens (includes the platen-contact compliance)
    double lateral_strain = 0;   //!< (w - w0) / w0 of the lateral walls (0 when the sides are free)
    double sigma1 = 0;           //!< mean platen stress: force / (current lateral-wall span or initial width)
    double sigma3 = 0;           //!< mean lateral-wall stress: force / current height (0 when free)
    double broken_fraction = 0;  //!< broken bonds / bonds made
    double kinetic = 0;          //!< J per metre of thickness
    double elastic = 0;          //!< J per metre, stored in the pair springs
};

struct LoadTest {
    double confining = 0;  //!< target sigma_3, Pa (0: free sides)
    std::vector<LoadRow> rows;
    Peak peak;                     //!< of sigma1
    double young = 0;              //!< Pa, slope between 10% and 50% of the peak's rise
    double ke_ratio_at_peak = 0;   //!< kinetic / elastic energy at the peak (the onset of failure)
    double ke_ratio_max = 0;       //!< largest kinetic / elastic energy while loading: after the ramp, from
                                   //!< 10% of the peak's rise up to the row before the peak
    bool quasi_static = false;     //!< ke_ratio_max below lab.ke_ratio_max
    double servo_error_max = 0;    //!< largest |sigma3 - target| / target from the ramp's end to the peak
    long consolidation_steps = 0;  //!< steps to bring all four walls to the confining stress
    std::string stop_reason;
    long steps = 0;          //!< axial loading steps
    double dt = 0;           //!< s
    double strain_rate = 0;  //!< 1/s at full speed
    int particles = 0, bonds = 0;
};

//! Runs the test on `sample` (built with lateral walls when confining > 0). `progress(strain,
//! sigma1)` is called now and then (may be empty). Throws GuardError if the guard trips.
LoadTest run_load_test(LabSample& sample, const LabSpec& lab, double confining,
                       const std::function<void(double, double)>& progress);

}  // namespace stratadem
