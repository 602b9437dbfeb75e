#pragma once
//! \file lab_fit.hpp  What the laboratory tests measure from their curves (SCIENCE.md §6): Young's
//! modulus as the slope of stress against strain between 10% and 50% of the peak, and the
//! Mohr-Coulomb envelope from peak stresses at several confining stresses. Compressive positive, Pa.
#include <vector>

namespace stratadem {

//! Peak of a curve: largest stress and its strain (the first such point).
struct Peak {
    double stress = 0, strain = 0;
    std::size_t index = 0;
};
Peak peak_of(const std::vector<double>& strain, const std::vector<double>& stress);

//! Least-squares slope of stress against strain over the points before the peak whose stress
//! rise above `stress0` lies between lo and hi of the peak's rise (default 10% and 50%), Pa.
//! stress0 is the stress at the start of the axial loading (sigma_3 in a biaxial test).
//! Returns 0 when fewer than 3 points qualify.
double secant_modulus(const std::vector<double>& strain, const std::vector<double>& stress, double stress0 = 0.0,
                      double lo = 0.1, double hi = 0.5);

//! sigma_1(peak) = ucs + q sigma_3 fitted by least squares; sin(phi) = (q - 1) / (q + 1),
//! c = ucs / (2 sqrt(q)). r2 is the coefficient of determination (1 for two points).
struct MohrCoulombFit {
    double q = 0, ucs = 0;      //!< slope, dimensionless; intercept, Pa
    double phi_deg = 0, c = 0;  //!< friction angle, degrees; cohesion, Pa
    double r2 = 0;
    double rms_residual = 0;  //!< Pa
    bool valid = false;       //!< false with fewer than two distinct sigma_3 or q <= 1
};
MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3, const std::vector<double>& sigma1_peak);

//! The peak sigma_1 of a Mohr-Coulomb material (phi in degrees, c in Pa) at confining sigma_3.
double mohr_coulomb_peak(double phi_deg, double c, double sigma3);

}  // namespace stratadem
