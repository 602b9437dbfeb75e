// The deposition-built pregrowth pack of the fault-fold scene (build_fault_fold: discs deposited
// onto the basement rows between smooth walls x in [0, W] up to the section height H, before any
// settling) and the 1/r radius-class draw.
#include "core/geometry/packing.hpp"
#include "core/geometry/random.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/scenes/fault_fold.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace stratadem {
namespace {

using testing::cover_discs;
using testing::same_bits;
using testing::small_fault_fold_toml;

// A small section at medium resolution: radii 6.25-15.625 m x 2 = 12.5-31.25 m, four classes.
constexpr double kWidth = 1200.0, kHeight = 600.0;

// The footwall fault face reaches slip + 4 r_max down the dip from the tip (x = W/2); 100 m of slip
// keeps it well inside the section, as in the full-size experiment (6250 m wide, 1500 m of slip).
constexpr double kSlip = 100.0;

std::vector<Disc> pregrowth_pack(std::uint64_t seed, Scene* keep = nullptr, double slip = kSlip)
{
    const SceneSpec spec =
        parse_scene(small_fault_fold_toml(kWidth, kHeight, "medium", seed) + "slip = " + std::to_string(slip) + "\n",
                    "pack_test.toml");
    Scene scene = build_fault_fold(spec);
    std::vector<Disc> cover = cover_discs(*scene.engine);
    if (keep) *keep = std::move(scene);
    return cover;
}

TEST(PregrowthPack, DenseOverlapFreeAndInsideTheSection)
{
    Scene scene;
    const std::vector<Disc> cover = pregrowth_pack(1, &scene);
    const FaultFoldGeometry g = fault_fold_geometry(scene.spec);
    ASSERT_DOUBLE_EQ(g.rmin, 12.5);
    ASSERT_DOUBLE_EQ(g.rmax, 31.25);
    ASSERT_GT(cover.size(), 300u);

    // Interior window: one largest diameter (2 r_max) in from the walls, the basement top (y = 0)
    // and the (ragged) top of the deposit, so that wall and surface effects are left out. The
    // window holds only ~300 discs and area_fraction counts a disc whole when its centre is in, so
    // one seed scatters by about +-0.015; the bound is on four seeds pooled. Measured (window
    // 1075 x 475 m): seeds 1-4 give 0.819, 0.829, 0.842, 0.845, pooled 0.834; seeds 1-20 range
    // 0.815-0.855 (mean 0.838); the whole section [0, W] x [0, H] gives 0.80-0.82.
    // Bound: pooled >= 0.82 (a random close pack of these discs; a loose one is ~0.75-0.80), and
    // every seed >= 0.80; at most the hexagonal maximum 0.9069 (else discs overlap).
    const double m = 2 * g.rmax;
    double pooled = 0;
    for (std::uint64_t seed : {1, 2, 3, 4}) {
        const std::vector<Disc> c = seed == 1 ? cover : pregrowth_pack(seed);
        const double phi = area_fraction(c, m, m, kWidth - m, kHeight - m);
        RecordProperty("area_fraction_seed" + std::to_string(seed), std::to_string(phi));
        EXPECT_GE(phi, 0.80) << "seed " << seed;
        EXPECT_LE(phi, 0.9069) << "seed " << seed;
        pooled += phi / 4;
    }
    RecordProperty("area_fraction_pooled", std::to_string(pooled));
    EXPECT_GE(pooled, 0.82);

    // overlap-free before settling: among the cover discs, and against the basement discs
    // (basement rows overlap each other by construction, so they are not checked among themselves)
    EXPECT_TRUE(overlap_free(cover, 1e-6));
    const std::vector<Disc> all = testing::all_discs(*scene.engine);
    const std::vector<Disc> basement(all.begin() + static_cast<std::ptrdiff_t>(cover.size()), all.end());
    ASSERT_GT(basement.size(), 50u);
    int against_basement = 0;
    for (const Disc& c : cover)
        for (const Disc& b : basement)
            if (std::hypot(c.x - b.x, c.y - b.y) < c.r + b.r - 1e-6) ++against_basement;
    EXPECT_EQ(against_basement, 0) << "cover discs overlapping the basement";

    // every disc between the walls and below the section height, and above the basement top row
    double top = -1e300;
    for (const Disc& d : cover) {
        EXPECT_GE(d.x - d.r, -1e-9) << "disc at (" << d.x << ", " << d.y << ") crosses the left wall";
        EXPECT_LE(d.x + d.r, kWidth + 1e-9) << "disc at (" << d.x << ", " << d.y << ") crosses the right wall";
        EXPECT_LE(d.y + d.r, kHeight + 1e-9) << "disc at (" << d.x << ", " << d.y << ") sticks out above H";
        EXPECT_GE(d.y, 0.0) << "disc at (" << d.x << ", " << d.y << ") is inside the basement";
        EXPECT_TRUE(d.r >= g.rmin - 1e-12 && d.r <= g.rmax + 1e-12) << d.r;
        top = std::max(top, d.y + d.r);
    }
    // and the section is filled up to H (within one largest diameter)
    EXPECT_GT(top, kHeight - 2 * g.rmax);
}

// The same small section with the scene's default 1500 m of slip: the footwall fault face then
// runs down to x = 600 + 1625 cos 70 = 1156 m, close to the right wall at 1200 m. No cover disc may
// be deposited below the basement top (inside the closed hanging-wall block under its top row).
TEST(PregrowthPack, NoCoverInsideTheBasementWhenTheFaultFaceNearsTheWall)
{
    Scene scene;
    const std::vector<Disc> cover = pregrowth_pack(1, &scene, 1500.0);
    int below = 0;
    double lowest = 1e300;
    for (const Disc& d : cover)
        if (d.y < 0) {
            ++below;
            lowest = std::min(lowest, d.y);
        }
    EXPECT_EQ(below, 0) << below << " of " << cover.size()
                        << " cover discs lie inside the basement (below y = 0), the lowest at y = " << lowest << " m";
}

TEST(PregrowthPack, SeedDeterministic)
{
    const std::vector<Disc> a = pregrowth_pack(7), b = pregrowth_pack(7), c = pregrowth_pack(8);
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(same_bits(a, b)) << "same seed, different pack";
    EXPECT_FALSE(same_bits(a, c)) << "different seeds, same pack";
    // the difference is not just in the order: the positions differ
    std::size_t same_position = 0;
    for (std::size_t k = 0; k < std::min(a.size(), c.size()); ++k)
        if (a[k].x == c[k].x && a[k].y == c[k].y && a[k].r == c[k].r) ++same_position;
    EXPECT_LT(same_position, a.size() / 2);
}

TEST(RadiusDraw, MeanAndClassFrequencies)
{
    const RadiusDraw draw(6.25, 15.625, 4);
    ASSERT_EQ(draw.sizes().size(), 4u);
    const std::vector<double> expected_sizes{6.25, 9.375, 12.5, 15.625};
    double inv_sum = 0;
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_DOUBLE_EQ(draw.sizes()[k], expected_sizes[k]);
        inv_sum += 1.0 / expected_sizes[k];
    }
    // P(k) = (1/r_k) / sum(1/r): the mean is the harmonic mean of the sizes, 4 / sum(1/r) = 9.74026 m
    // (the header's "9.74 m")
    const double mean = 4.0 / inv_sum;
    EXPECT_NEAR(draw.mean(), mean, 1e-9);
    EXPECT_NEAR(draw.mean(), 9.74, 0.005);

    Random rng(12345);
    const int n = 100000;
    std::vector<int> count(4, 0);
    double rsum = 0;
    for (int i = 0; i < n; ++i) {
        const std::size_t k = draw.next(rng);
        ASSERT_LT(k, 4u);
        ++count[k];
        rsum += draw.sizes()[k];
    }
    for (std::size_t k = 0; k < 4; ++k) {
        const double w = (1.0 / expected_sizes[k]) / inv_sum;
        const double f = static_cast<double>(count[k]) / n;
        EXPECT_NEAR(f, w, 0.02 * w) << "class " << k << " (r = " << expected_sizes[k] << " m)";
    }
    EXPECT_NEAR(rsum / n, mean, 0.02 * mean);
}

}  // namespace
}  // namespace stratadem
