#pragma once
//! \file lab_spec.hpp  The virtual rock laboratory's settings (a scene's [lab] table, SI units):
//! the sample cut from the experiments' packing generator at a resolution, its loading, and the
//! angle-of-repose pile. See docs/calibration.md.
#include "core/spec/resolution.hpp"

#include <string>
#include <vector>

namespace stratadem {

//! lab.packing (names "deposit", "hex").
enum class LabPacking { deposit = 0, hex = 1 };

struct LabSpec {
    bool enabled = false;                       //!< true when the scene has a [lab] table
    std::string material;                       //!< name of the [[material]] under test (required)
    Resolution resolution = Resolution::paper;  //!< radii x1, x2, x4 (core/spec/resolution.hpp)
    double radius_min = 6.25;                   //!< m at paper resolution (as [fault_fold])
    double radius_max = 15.625;                 //!< m at paper resolution
    int radius_classes = 4;                     //!< equally spaced radius sizes, drawn with weights 1/r
    LabPacking packing = LabPacking::deposit;   //!< deposit: the experiments' generator; hex: a regular hexagonal
                                                //!< block of discs of radius radius_max (a check of the test itself)
    double bond_tolerance = 0.1;                //!< m at paper resolution: touching pairs closer than this bond
    double preload = 1.0e6;                     //!< Pa: isotropic seating stress under which the sample is bonded, then
                             //!< unloaded (docs/calibration.md shows 28 MPa, the cover's mid-depth stress)
    double relax_time = 60.0;         //!< s of model time a fresh bonded sample may take to come to rest
    double width_diameters = 16.0;    //!< sample width in mean element diameters (>= 15)
    double aspect = 2.0;              //!< sample height / width
    double strain_per_step = 1.0e-7;  //!< axial strain increment per time step at full platen speed
    long ramp_steps = 5000;           //!< steps over which the platen speed ramps up from zero
    double max_strain = 0.1;          //!< axial strain at which a test stops in any case
    double stop_fraction = 0.7;       //!< a test stops once the stress falls below this fraction of its peak
    std::vector<double> confining{0.0, 2.0e6, 5.0e6, 10.0e6, 20.0e6};  //!< biaxial sigma_3 values, Pa (0 = unconfined)
    double servo_gain = 0.01;              //!< lateral-wall servo: fraction of the stress error corrected per
                                           //!< step, estimated with the lattice modulus 2 kn / sqrt(3)
    double ke_ratio_max = 1.0e-3;          //!< quasi-static check: kinetic / elastic energy at the peak below this
    long record_every = 500;               //!< steps between rows of the stress-strain curve
    double repose_width_diameters = 30.0;  //!< repose: width of the collapsing column, mean element diameters
    double repose_aspect = 1.0;            //!< repose: column height / width
    double repose_time = 400.0;            //!< repose: s of model time the pile is given to come to rest (upper bound)
    double repose_max_speed = 0.01;        //!< repose: m/s, the pile is at rest once every element is slower
    //! Length scale factor of the resolution: 1, 2 or 4 (core/spec/resolution.hpp).
    double scale() const { return length_scale(resolution); }
};

}  // namespace stratadem
