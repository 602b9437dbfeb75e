// Growth-strata deposition (core/geometry/deposition.hpp): discs rest on the deposit, never above sea level
// or overlapping, fill a known box of accommodation densely, and stop when it is full.
#include "core/geometry/deposition.hpp"
#include "core/geometry/packing.hpp"
#include "core/geometry/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace stratadem {
namespace {

constexpr double kFloorR = 10.0;

//! A flat floor of touching discs of radius 10 m, centres at y = 0, between walls at 0 and width
//! (the end discs touch the walls); the floor top is at y = 10 m.
std::vector<Disc> flat_floor(double width)
{
    std::vector<Disc> floor;
    const int n = static_cast<int>(std::floor(width / (2 * kFloorR)));
    for (int k = 0; k < n; ++k) floor.push_back({kFloorR + 2 * kFloorR * k, 0.0, kFloorR});
    return floor;
}

struct Box {
    double width, sea_level;
    DepositionLimits limits() const
    {
        DepositionLimits lim;
        lim.x_left = 0;
        lim.x_right = width;
        lim.sea_level = sea_level;
        return lim;
    }
};

std::vector<Disc> fill(const std::vector<Disc>& existing, const DepositionLimits& lim, std::uint64_t seed,
                       const RadiusDraw& draw)
{
    Random rng(seed);
    return deposit(existing, lim, draw.sizes(), [&] { return draw.next(rng); });
}

std::vector<Disc> joined(std::vector<Disc> a, const std::vector<Disc>& b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// a box 600 m wide, sea level 300 m above the floor top; the paper's radius classes
const Box kBox{600.0, kFloorR + 300.0};

TEST(Deposition, NeverAboveSeaLevelNorOverlapping)
{
    const std::vector<Disc> floor = flat_floor(kBox.width);
    const DepositionLimits lim = kBox.limits();
    const RadiusDraw draw(6.25, 15.625, 4);
    const std::vector<Disc> placed = fill(floor, lim, 3, draw);
    ASSERT_GT(placed.size(), 100u);
    for (const Disc& d : placed) {
        EXPECT_LE(d.y + d.r, lim.sea_level) << "disc at (" << d.x << ", " << d.y << ", r " << d.r << ")";
        EXPECT_GE(d.x - d.r, lim.x_left - 1e-9);
        EXPECT_LE(d.x + d.r, lim.x_right + 1e-9);
        EXPECT_GE(d.y, kFloorR) << "disc below the floor top";
    }
    // no overlap among the new discs, nor with the existing floor (checked pair by pair here, so
    // that the test does not rest on overlap_free alone)
    const double tol = 1e-6;
    for (std::size_t i = 0; i < placed.size(); ++i) {
        for (const Disc& f : floor)
            ASSERT_GE(std::hypot(placed[i].x - f.x, placed[i].y - f.y), placed[i].r + f.r - tol)
                << "new disc " << i << " overlaps the floor";
        for (std::size_t j = i + 1; j < placed.size(); ++j)
            ASSERT_GE(std::hypot(placed[i].x - placed[j].x, placed[i].y - placed[j].y), placed[i].r + placed[j].r - tol)
                << "new discs " << i << " and " << j << " overlap";
    }
    EXPECT_TRUE(overlap_free(joined(floor, placed), tol));
}

TEST(Deposition, FillsABoxOfAccommodationAndStopsWhenFull)
{
    const std::vector<Disc> floor = flat_floor(kBox.width);
    const DepositionLimits lim = kBox.limits();
    const RadiusDraw draw(6.25, 15.625, 4);
    const std::vector<Disc> placed = fill(floor, lim, 11, draw);

    // Area fraction of the new discs in the box (walls, floor top to sea level), whole box and an
    // interior window one largest diameter (2 r_max) in from each side. Measured (seed 11): whole box
    // 0.819, interior 0.830. Bounds: >= 0.80 and >= 0.82.
    const double phi_box = area_fraction(placed, 0, kFloorR, kBox.width, kBox.sea_level);
    const double rmax = 15.625;
    const double phi_in =
        area_fraction(placed, 2 * rmax, kFloorR + 2 * rmax, kBox.width - 2 * rmax, kBox.sea_level - 2 * rmax);
    RecordProperty("area_fraction_box", std::to_string(phi_box));
    RecordProperty("area_fraction_interior", std::to_string(phi_in));
    EXPECT_GE(phi_box, 0.80);
    EXPECT_GE(phi_in, 0.82);
    // the top is filled: some disc reaches within one smallest diameter of sea level in every
    // column two r_max wide
    for (double x0 = 0; x0 + 2 * rmax <= kBox.width; x0 += 2 * rmax) {
        double top = -1e300;
        for (const Disc& d : placed)
            if (d.x >= x0 && d.x < x0 + 2 * rmax) top = std::max(top, d.y + d.r);
        EXPECT_GT(top, kBox.sea_level - 2 * 6.25) << "column at x = " << x0;
    }

    // full: a second call adds nothing, whatever the seed
    const std::vector<Disc> all = joined(floor, placed);
    for (std::uint64_t seed : {11, 12}) EXPECT_TRUE(fill(all, lim, seed, draw).empty()) << "seed " << seed;

    // and raising sea level by 100 m adds discs on top, only above the old deposit
    DepositionLimits higher = lim;
    higher.sea_level += 100.0;
    const std::vector<Disc> more = fill(all, higher, 12, draw);
    EXPECT_GT(more.size(), 20u);
    for (const Disc& d : more) EXPECT_LE(d.y + d.r, higher.sea_level);
    EXPECT_TRUE(overlap_free(joined(all, more), 1e-6));

    // max_discs caps the count
    Random rng(11);
    EXPECT_EQ(deposit(
                  floor, lim, draw.sizes(), [&] { return draw.next(rng); }, 17)
                  .size(),
              17u);
}

TEST(Deposition, DeterministicForASeed)
{
    const std::vector<Disc> floor = flat_floor(kBox.width);
    const RadiusDraw draw(6.25, 15.625, 4);
    const std::vector<Disc> a = fill(floor, kBox.limits(), 5, draw), b = fill(floor, kBox.limits(), 5, draw),
                            c = fill(floor, kBox.limits(), 6, draw);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].x, b[k].x);
        EXPECT_EQ(a[k].y, b[k].y);
        EXPECT_EQ(a[k].r, b[k].r);
    }
    bool differ = a.size() != c.size();
    for (std::size_t k = 0; !differ && k < a.size(); ++k) differ = a[k].x != c[k].x || a[k].r != c[k].r;
    EXPECT_TRUE(differ);
}

TEST(Deposition, NothingWhereNoElementFits)
{
    const RadiusDraw draw(6.25, 15.625, 4);
    // a box narrower than the smallest element (2 r_min = 12.5 m): nothing, and no crash
    const std::vector<Disc> narrow_floor{{5.0, 0.0, 5.0}};
    DepositionLimits narrow;
    narrow.x_left = 0;
    narrow.x_right = 12.0;
    narrow.sea_level = 300.0;
    EXPECT_TRUE(fill(narrow_floor, narrow, 1, draw).empty());
    // a box exactly one smallest element wide takes a column of smallest elements only
    narrow.x_right = 12.5 + 1e-9;
    const std::vector<Disc> column = fill(narrow_floor, narrow, 1, draw);
    EXPECT_FALSE(column.empty());
    for (const Disc& d : column) {
        EXPECT_EQ(d.r, 6.25);
        EXPECT_LE(d.y + d.r, narrow.sea_level);
    }
    // sea level below where the smallest element could rest (in a saddle of the floor its top
    // would be at sqrt(16.25^2 - 10^2) + 6.25 = 19.06 m): no accommodation
    const std::vector<Disc> floor = flat_floor(kBox.width);
    DepositionLimits drowned = kBox.limits();
    drowned.sea_level = kFloorR + 5.0;
    EXPECT_TRUE(fill(floor, drowned, 1, draw).empty());
    // no radius classes
    Random rng(1);
    EXPECT_TRUE(deposit(floor, kBox.limits(), {}, [&] { return std::size_t(0); }).empty());
}

}  // namespace
}  // namespace stratadem
