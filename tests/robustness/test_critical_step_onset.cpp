// The critical-step estimate against the measured onset of instability (docs/stability.md). The
// scenes are the study's: a free bonded chain and a free bonded 8 x 8 hexagonal block, perturbed by
// up to 0.01 m, no gravity, no damping. dt is scanned upward (bisection) until the energy blows up.
// - chain: the estimate 2 / sqrt(2 Z k / m), Z = 2, is the exact bound of the shortest mode, so the
//   onset must be within 10% of the estimate;
// - hex block: the estimate (Z = 6) is a Gershgorin bound, sqrt 2 below the lattice's exact bound
//   2 / sqrt(6 kn / m); the onset must be within 10% of that exact bound, and above the estimate.
#include "core/scene/scene_reader.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "experiments/studies/stability_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace stratadem;

namespace {

SceneSpec stability_scene(const std::string& name)
{
    return read_scene(std::string(STRATADEM_SOURCE_DIR) + "/experiments/stability/" + name);
}

constexpr long kSteps = 3000;

}  // namespace

TEST(CriticalStepOnset, ChainBlowsUpWithinTenPercentOfTheEstimate)
{
    const SceneSpec spec = stability_scene("chain_free.toml");
    const Scene scene = build_scene(spec);
    const double m = spec.materials[0].density * M_PI * 10.0 * 10.0;
    EXPECT_EQ(scene.critical.coordination, 2);
    EXPECT_NEAR(scene.critical.dt, 1.0 / std::sqrt(spec.materials[0].kn / m), 1e-12);  // exact chain bound
    const OnsetScan s = scan_onset(spec, kSteps);
    const double onset = 0.5 * (s.stable + s.unstable);
    std::printf("chain: bounded at %.4f, blows up at %.4f x estimate (%d trials)\n", s.stable, s.unstable, s.trials);
    EXPECT_NEAR(onset, 1.0, 0.10);
    EXPECT_TRUE(bounded_at(spec, 0.95, kSteps));
    EXPECT_FALSE(bounded_at(spec, 1.05, kSteps));
}

TEST(CriticalStepOnset, HexBlockBlowsUpWithinTenPercentOfTheLatticeBound)
{
    const SceneSpec spec = stability_scene("hex_free.toml");
    const Scene scene = build_scene(spec);
    const double m = spec.materials[0].density * M_PI * 10.0 * 10.0, kn = spec.materials[0].kn;
    EXPECT_EQ(scene.critical.coordination, 6);
    const double exact = 2.0 / std::sqrt(6.0 * kn / m);  // SCIENCE.md section 6, ks = 0
    EXPECT_NEAR(exact / scene.critical.dt, std::sqrt(2.0), 1e-9);
    const OnsetScan s = scan_onset(spec, kSteps);
    const double onset = 0.5 * (s.stable + s.unstable) * scene.critical.dt;
    std::printf("hex: bounded at %.4f, blows up at %.4f x estimate; onset / exact lattice bound %.4f\n", s.stable,
                s.unstable, onset / exact);
    EXPECT_NEAR(onset / exact, 1.0, 0.10);
    EXPECT_GE(s.stable, 1.0) << "the estimate must be on the safe side";
}
