// The laboratory tests on real samples: the UCS-test modulus of a regular hexagonal bonded block
// is 2 kn / sqrt(3) within 2%; the biaxial servo holds the confining stress within 2% during
// loading; samples are cut at every resolution with the same size in element diameters.
#include "core/scene/scene_reader.hpp"
#include "experiments/rocklab/sample.hpp"
#include "experiments/rocklab/tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace stratadem;

namespace {

SceneSpec lab_scene(const std::string& lab_keys,
                    const std::string& material = "kn = 2.0e9\neps_b = 0.01\nbond = \"all\"\n")
{
    const std::string text = "[scene]\nname = \"lab-test\"\nseed = 3\ngravity = [0.0, 0.0]\ndamping = 0.5\n"
                             "[[material]]\nname = \"rock\"\ndensity = 2500.0\n" +
                             material + "[lab]\nmaterial = \"rock\"\n" + lab_keys;
    return parse_scene(text, "lab-test.toml");
}

}  // namespace

TEST(LabTests, UcsModulusOfAHexagonalBondedBlockIsTheLatticeModulus)
{
    // small strains only: the modulus is fitted between 10% and 50% of the largest stress reached
    const SceneSpec spec = lab_scene("packing = \"hex\"\npreload = 0.0\nmax_strain = 0.003\nstrain_per_step = 2e-7\n");
    const LoadTest t = lab_ucs(spec, {});
    const double lattice = 2 * 2.0e9 / std::sqrt(3.0);
    EXPECT_NEAR(t.young / lattice, 1.0, 0.02) << "E = " << t.young;
    EXPECT_TRUE(t.quasi_static) << "KE/elastic " << t.ke_ratio_at_peak;
    EXPECT_EQ(t.rows.back().broken_fraction, 0.0);
}

TEST(LabTests, BiaxialServoHoldsTheConfiningStressWithinTwoPercent)
{
    const SceneSpec spec = lab_scene("resolution = \"coarse\"\nconfining = [5.0e6]\nmax_strain = 0.004\n",
                                     "kn = 2.0e9\neps_b = 0.01\nbond = \"all\"\n");
    const BiaxialSeries b = lab_biaxial(spec, {});
    ASSERT_EQ(b.tests.size(), 1u);
    const LoadTest& t = b.tests[0];
    EXPECT_GT(t.consolidation_steps, 0);
    EXPECT_LT(t.servo_error_max, 0.02);
    // and it did hold during loading: every row after the ramp within 2% of 5 MPa
    int rows = 0;
    for (const LoadRow& r : t.rows)
        if (r.step >= spec.lab.ramp_steps) {
            EXPECT_NEAR(r.sigma3, 5e6, 0.02 * 5e6) << "step " << r.step;
            ++rows;
        }
    EXPECT_GT(rows, 10);
    EXPECT_GT(t.rows.back().sigma1, 5e6);  // the axial stress rose above the confinement
}

TEST(LabTests, SampleSizeIsInElementDiametersAtEveryResolution)
{
    for (const char* res : {"paper", "medium", "coarse"}) {
        const SceneSpec spec =
            lab_scene(std::string("resolution = \"") + res + "\"\npreload = 0.0\nrelax_time = 1.0\n");
        const LabGeometry g = lab_geometry(spec);
        const LabSample s = make_lab_sample(spec, false);
        EXPECT_NEAR(g.width / (2 * g.mean_radius), 16.0, 1e-9) << res;
        EXPECT_NEAR(s.width() / g.width, 1.0, 0.1) << res;
        EXPECT_NEAR(s.height() / s.width(), 2.0, 0.15) << res;
        const int n = s.scene.engine->state().n;
        EXPECT_GT(n, 400) << res;  // the same ~470 elements, whatever the radii
        EXPECT_LT(n, 560) << res;
        EXPECT_GT(s.bonds, n) << res;
    }
}
