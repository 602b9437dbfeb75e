// The laboratory's curve analysis (core/lab/lab_fit): the Mohr-Coulomb fit recovers a known friction
// angle and cohesion from peak stresses exactly, and the 10-50% secant modulus of a curve.
#include "core/lab/lab_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace stratadem;

TEST(LabFit, MohrCoulombRecoversKnownFrictionAngleAndCohesion)
{
    for (double phi : {20.0, 35.0, 45.0})
        for (double c : {0.5e6, 2.8e6, 10e6}) {
            std::vector<double> s3{0.0, 2e6, 5e6, 10e6, 20e6}, s1;
            for (double s : s3) s1.push_back(mohr_coulomb_peak(phi, c, s));
            const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
            ASSERT_TRUE(f.valid);
            EXPECT_NEAR(f.phi_deg, phi, 1e-9) << "c " << c;
            EXPECT_NEAR(f.c, c, 1e-6 * c) << "phi " << phi;
            EXPECT_NEAR(f.r2, 1.0, 1e-12);
            EXPECT_LT(f.rms_residual, 1e-6);
        }
    // SCIENCE.md §6: (35 deg, 2.8 MPa) gives q = 3.69 and UCS = 10.8 MPa
    const std::vector<double> s3{0.0, 10e6};
    const MohrCoulombFit f =
        fit_mohr_coulomb(s3, {mohr_coulomb_peak(35, 2.8e6, 0), mohr_coulomb_peak(35, 2.8e6, 10e6)});
    EXPECT_NEAR(f.q, 3.69, 0.005);
    EXPECT_NEAR(f.ucs, 10.75e6, 0.01e6);
}

TEST(LabFit, MohrCoulombFitReportsScatterAndRefusesDegenerateInput)
{
    // scattered peaks: a least-squares line with R^2 below 1 and the residual reported
    const std::vector<double> s3{0.0, 5e6, 10e6, 20e6};
    std::vector<double> s1;
    for (std::size_t i = 0; i < s3.size(); ++i) s1.push_back(mohr_coulomb_peak(30, 3e6, s3[i]) + (i % 2 ? 1e6 : -1e6));
    const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
    EXPECT_TRUE(f.valid);
    EXPECT_LT(f.r2, 1.0);
    EXPECT_GT(f.rms_residual, 0.5e6);
    EXPECT_NEAR(f.phi_deg, 30.0, 2.0);
    // one confining stress only, or a slope q <= 1 (no friction), gives no valid fit
    EXPECT_FALSE(fit_mohr_coulomb({5e6, 5e6}, {20e6, 21e6}).valid);
    EXPECT_FALSE(fit_mohr_coulomb({0.0}, {20e6}).valid);
    EXPECT_FALSE(fit_mohr_coulomb({0.0, 10e6}, {5e6, 12e6}).valid);
}

TEST(LabFit, SecantModulusFitsTheTenToFiftyPercentPart)
{
    // linear to 30 MPa at E = 1.2 GPa, softening to the peak at 40 MPa, then a drop
    std::vector<double> eps, sig;
    for (int i = 0; i <= 400; ++i) {
        const double e = i * 1e-4;
        double s = 1.2e9 * e;
        if (s > 30e6) s = 30e6 + 10e6 * std::tanh((s - 30e6) / 10e6) * 1.0;
        eps.push_back(e);
        sig.push_back(s);
    }
    eps.push_back(0.0402);
    sig.push_back(5e6);
    const Peak p = peak_of(eps, sig);
    EXPECT_GT(p.stress, 30e6);
    EXPECT_NEAR(secant_modulus(eps, sig), 1.2e9, 1e-6 * 1.2e9);
    // with a stress offset (a biaxial test starts at sigma_3): the window is on the rise above it
    std::vector<double> shifted = sig;
    for (double& s : shifted) s += 5e6;
    EXPECT_NEAR(secant_modulus(eps, shifted, 5e6), 1.2e9, 1e-6 * 1.2e9);
    // too few points in the window
    EXPECT_EQ(secant_modulus({0.0, 0.01}, {0.0, 1e6}), 0.0);
}
