// Onlap (repro/onlap.*): how far short of the fault a growth horizon ends on the hanging-wall side, on
// hand-made profiles (gaps bridged or not, a footwall patch, no profile), and the ensemble's growthp_onlap_m
// rows (repro/ensemble.*): the median over a package's horizons, from the top pregrowth horizon's split_x.
#include "repro/ensemble.hpp"
#include "repro/onlap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace stratadem;

namespace {

constexpr double kNaN = metrics_nan;

//! A horizon on 100 bins of 20 m (centres 10 … 1990 m): valid (z = 50 m) from bin `first` to `last`.
HorizonRecord horizon(int layer, int package, int first, int last)
{
    HorizonRecord h;
    h.layer = layer;
    h.package = package;
    HorizonProfile p;
    p.x0_m = 10, p.dx_m = 20;
    p.z_m.assign(100, kNaN);
    for (int i = first; i <= last; ++i) p.z_m[i] = 50;
    p.z_raw_m = p.z_m, p.dip_deg.assign(100, 0.0);
    h.profile = p;
    return h;
}

TEST(Onlap, DistanceFromTheFaultToTheFootwallEndOfTheHangingWallPiece)
{
    const double fault_x = 810;  // bin 40's centre
    // ends at bin 60 (x = 1210 m): 400 m into the hanging wall, short of the fault
    EXPECT_DOUBLE_EQ(onlap_distance_m(horizon(5, 1, 60, 99), fault_x), 400);
    // runs across the fault to the footwall end: negative
    EXPECT_DOUBLE_EQ(onlap_distance_m(horizon(5, 1, 0, 99), fault_x), -800);
    // a patchy layer: gaps of two empty bins are bridged, three are its end
    HorizonRecord patchy = horizon(5, 1, 30, 99);
    patchy.profile->z_m[50] = patchy.profile->z_m[51] = kNaN;  // two: bridged
    EXPECT_DOUBLE_EQ(onlap_distance_m(patchy, fault_x), -200);
    patchy.profile->z_m[45] = patchy.profile->z_m[46] = patchy.profile->z_m[47] = kNaN;  // three: the end
    EXPECT_DOUBLE_EQ(onlap_distance_m(patchy, fault_x), 160);                            // bin 48
    // empty bins at the hanging-wall end are skipped while the piece stays within 1000 m of it
    EXPECT_DOUBLE_EQ(onlap_distance_m(horizon(5, 1, 60, 80), fault_x), 400);
    // a footwall patch is no hanging-wall horizon; nor is a horizon without a profile or a fault position
    EXPECT_TRUE(std::isnan(onlap_distance_m(horizon(5, 1, 0, 30), fault_x)));
    HorizonRecord bare;
    EXPECT_TRUE(std::isnan(onlap_distance_m(bare, fault_x)));
    EXPECT_TRUE(std::isnan(onlap_distance_m(horizon(5, 1, 60, 99), kNaN)));
}

TEST(Onlap, EnsembleRowIsTheMedianOverEachPackage)
{
    MetricsEntry e;
    e.top_pregrowth_layer = 1;
    e.horizons = {horizon(1, 0, 0, 99),  horizon(2, 1, 60, 99), horizon(3, 1, 70, 99),
                  horizon(4, 1, 90, 99), horizon(5, 2, 30, 99), horizon(6, 2, 20, 99)};
    e.horizons[0].split_x_m = 810;
    e.horizons[1].profile.reset();  // no profile: left out of the median
    EXPECT_DOUBLE_EQ(entry_metric(e, "growth1_onlap_m"), 0.5 * (600 + 1000));
    EXPECT_DOUBLE_EQ(entry_metric(e, "growth2_onlap_m"), 0.5 * (-200 - 400));
    e.horizons[0].split_x_m = kNaN;  // no fault position: no value
    EXPECT_TRUE(std::isnan(entry_metric(e, "growth1_onlap_m")));
}

}  // namespace
