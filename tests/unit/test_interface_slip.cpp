// Interface slip from particle tracks (repro/interface_slip*): layered hexagonal packs moved by known fields.
// Slip between layers is measured exactly; rigid motion, rotation and continuous shear give none; a dipping
// interface is measured along its own tangent; increments add; zones, far fields and the command's errors.
#include "core/io/atomic_file.hpp"
#include "core/io/snapshot_io.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/commands/interface_slip.hpp"
#include "repro/interface_slip.hpp"
#include "repro/interface_slip_run.hpp"
#include "tests/support/layered_pack.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

namespace fs = std::filesystem;
using namespace stratadem;
using stratadem::testing::layered_pack;
using stratadem::testing::TempDir;

namespace {

constexpr double kPi = 3.14159265358979323846;

//! `f` with every particle moved by u(x, y, layer).
Frame moved(const Frame& f, const std::function<void(double x, double y, int layer, double& ux, double& uy)>& u)
{
    Frame g = f;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        double ux = 0, uy = 0;
        u(f.x[i], f.y[i], f.layer[i], ux, uy);
        g.x[i] += ux;
        g.y[i] += uy;
    }
    return g;
}

//! The largest |slip - expected| over every measured bin of every interface, and how many bins were measured.
double worst_error(const InterfaceSlipIncrement& inc, const std::function<double(int lower_layer)>& expected, int& bins)
{
    double worst = 0;
    bins = 0;
    for (const InterfaceIncrement& i : inc.interfaces)
        for (std::size_t b = 0; b < i.slip.size(); ++b)
            if (i.count[b] > 0) {
                worst = std::max(worst, std::fabs(i.slip[b] - expected(i.lower_layer)));
                ++bins;
            }
    return worst;
}

constexpr double kWidth = 2000, kHeight = 300, kRadius = 5, kLayer = 100;

}  // namespace

TEST(InterfaceSlip, LayersShiftedAlongTheirInterfaceGiveTheirRelativeShift)
{
    const Frame f = layered_pack(kWidth, kHeight, kRadius, kLayer);
    // layer 1 moved 0.5 m to +x, layer 2 1.5 m: interface 0|1 slips 0.5 m, interface 1|2 1.0 m; a common
    // translation on top changes nothing
    const Frame g = moved(f, [](double, double, int layer, double& ux, double& uy) {
        ux = 3.0 + (layer == 1 ? 0.5 : layer == 2 ? 1.5 : 0.0);
        uy = -2.0;
    });
    const InterfaceSlipIncrement inc = interface_slip_increment(f, g, kWidth, InterfaceSlipOptions{});
    ASSERT_EQ(inc.interfaces.size(), 2u);
    EXPECT_EQ(inc.interfaces[0].lower_layer, 0);
    EXPECT_EQ(inc.interfaces[0].upper_layer, 1);
    EXPECT_EQ(inc.bins, 20);
    EXPECT_DOUBLE_EQ(inc.fit_radius, 4 * kRadius);
    int bins = 0;
    EXPECT_LT(worst_error(
                  inc, [](int lower) { return lower == 0 ? 0.5 : 1.0; }, bins),
              1e-9);
    EXPECT_EQ(bins, 40);  // every bin of both interfaces measured
    EXPECT_GT(inc.interfaces[0].pairs, 150);
    EXPECT_NEAR(inc.interfaces[0].z_ref, 100.0, kRadius);
    EXPECT_NEAR(inc.interfaces[1].z_ref, 200.0, kRadius);
}

TEST(InterfaceSlip, ContinuousMotionGivesNoSlip)
{
    const Frame f = layered_pack(kWidth, kHeight, kRadius, kLayer);
    const double a = 10 * kPi / 180, c = std::cos(a), s = std::sin(a);
    // a rigid rotation by 10 degrees about (1000, 150), and a simple shear of 0.2 with a stretch
    for (const Frame& g : {moved(f,
                                 [&](double x, double y, int, double&ux, double&uy) {
                                     ux = c * (x - 1000) - s * (y - 150) + 1000 - x;
                                     uy = s * (x - 1000) + c * (y - 150) + 150 - y;
                                 }),
                           moved(f, [](double x, double y, int, double&ux, double&uy) {
                               ux = 0.2 * y + 0.01 * x;
                               uy = -0.005 * y;
                           })}) {
        const InterfaceSlipIncrement inc = interface_slip_increment(f, g, kWidth, InterfaceSlipOptions{});
        int bins = 0;
        EXPECT_LT(worst_error(
                      inc, [](int) { return 0.0; }, bins),
                  1e-9);
        EXPECT_EQ(bins, 40);
    }
}

TEST(InterfaceSlip, ADippingInterfaceSlipsAlongItsOwnTangent)
{
    // the pack rotated by 30 degrees (interfaces rising to +x), then layer 2 moved 0.8 m along the tangent
    // (cos 30, sin 30) and layer 1 0.8 m against it: +0.8 m on 0|1, +0.8 m on 1|2
    const Frame flat = layered_pack(kWidth, 3 * kLayer, kRadius, kLayer);
    const double a = 30 * kPi / 180, c = std::cos(a), s = std::sin(a);
    Frame f = moved(flat, [&](double x, double y, int, double& ux, double& uy) {
        ux = c * x - s * y - x;
        uy = s * x + c * y - y;
    });
    const Frame g = moved(f, [&](double, double, int layer, double& ux, double& uy) {
        const double along = layer == 2 ? 0.8 : layer == 0 ? -0.8 : 0.0;
        ux = along * c;
        uy = along * s;
    });
    const InterfaceSlipIncrement inc = interface_slip_increment(f, g, kWidth, InterfaceSlipOptions{});
    ASSERT_EQ(inc.interfaces.size(), 2u);
    int bins = 0;
    EXPECT_LT(worst_error(
                  inc, [](int) { return 0.8; }, bins),
              1e-9);
    EXPECT_GT(bins, 20);
    // the same motion along x only: the tangential part, 0.8 cos 30
    const Frame h = moved(f, [&](double, double, int layer, double& ux, double&) {
        ux = layer == 2 ? 0.8 : layer == 0 ? -0.8 : 0.0;
    });
    EXPECT_LT(worst_error(
                  interface_slip_increment(f, h, kWidth, InterfaceSlipOptions{}), [&](int) { return 0.8 * c; }, bins),
              1e-9);
}

TEST(InterfaceSlip, OnlyPregrowthElementsPresentInBothFramesCount)
{
    Frame f = layered_pack(kWidth, kHeight, kRadius, kLayer);
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.layer[i] == 2) f.package[i] = 1;  // layer 2 is growth: one interface left
    Frame g = moved(f, [](double, double, int layer, double& ux, double&) { ux = layer >= 1 ? 0.25 : 0.0; });
    g.body[0] = 0;  // a kinematic element is not a track
    const InterfaceSlipIncrement inc = interface_slip_increment(f, g, kWidth, InterfaceSlipOptions{});
    ASSERT_EQ(inc.interfaces.size(), 1u);
    int bins = 0;
    EXPECT_LT(worst_error(
                  inc, [](int) { return 0.25; }, bins),
              1e-9);
    Frame bad = g;
    bad.layer.pop_back();
    EXPECT_THROW(interface_slip_increment(f, bad, kWidth, InterfaceSlipOptions{}), std::invalid_argument);
    InterfaceSlipOptions o;
    o.bin_width = 0;
    EXPECT_THROW(interface_slip_increment(f, g, kWidth, o), std::invalid_argument);
}

TEST(InterfaceSlip, IncrementsAddBinByBin)
{
    const Frame f = layered_pack(kWidth, kHeight, kRadius, kLayer);
    // slip on 0|1 that grows to +x: 0.001 x m, then a uniform 0.3 m more
    const Frame g =
        moved(f, [](double x, double, int layer, double& ux, double&) { ux = layer >= 1 ? 1e-3 * x : 0.0; });
    InterfaceSlipAccumulator acc;
    acc.add(interface_slip_increment(f, g, kWidth, InterfaceSlipOptions{}));
    const Frame h = moved(g, [](double, double, int layer, double& ux, double&) { ux = layer >= 1 ? 0.3 : 0.0; });
    acc.add(interface_slip_increment(g, h, kWidth, InterfaceSlipOptions{}));
    ASSERT_EQ(acc.profiles().size(), 2u);
    const InterfaceSlipProfile& p = acc.profiles()[0];
    ASSERT_EQ(p.slip.size(), 20u);
    for (int b = 0; b < 20; ++b) {
        EXPECT_EQ(p.increments[b], 2);
        // the slip at a pair's midpoint x is 1e-3 x: its bin mean lies within the bin's range
        EXPECT_GE(p.slip[b], 1e-3 * b * 100 + 0.3 - 1e-9);
        EXPECT_LE(p.slip[b], 1e-3 * (b + 1) * 100 + 0.3 + 1e-9);
    }
    for (const double v : acc.profiles()[1].slip) EXPECT_NEAR(v, 0.0, 1e-9);  // 1|2 moved together
}

TEST(InterfaceSlip, ZoneFromTheFirstToTheLastBinAboveTheThresholdWithinTheWindow)
{
    //              0    1    2    3    4    5    6    7    8    9
    const std::vector<double> s{9.0, 0.2, 0.5, 2.0, 0.4, 3.0, -5.0, NAN, 2.5, 0.1};
    // window [0, 1000]: bins 0, 3, 5, 6, 8 reach 1 m: the zone is bins 0..8, the largest bin 0 (9 m)
    InterfaceSlipZone z = interface_slip_zone(s, 100, 1.0, 0, 1000);
    EXPECT_EQ(z.first, 0);
    EXPECT_EQ(z.last, 8);
    EXPECT_DOUBLE_EQ(z.max_abs, 9.0);
    EXPECT_DOUBLE_EQ(z.x_max, 50.0);
    EXPECT_TRUE(z.at_window_edge);
    // window [200, 1000] (bins 2..9): bins 3..8, the largest |slip| bin 6 (5 m)
    z = interface_slip_zone(s, 100, 1.0, 200, 1000);
    EXPECT_EQ(z.first, 3);
    EXPECT_EQ(z.last, 8);
    EXPECT_DOUBLE_EQ(z.x0, 300.0);
    EXPECT_DOUBLE_EQ(z.x1, 900.0);
    EXPECT_DOUBLE_EQ(z.width(), 600.0);
    EXPECT_DOUBLE_EQ(z.x_max, 650.0);
    EXPECT_FALSE(z.at_window_edge);
    EXPECT_DOUBLE_EQ(z.most_negative, -5.0);
    EXPECT_DOUBLE_EQ(z.most_positive, 3.0);           // bin 8 (2.5) is in, bin 0 (9) is not
    z = interface_slip_zone(s, 100, 2.8, 200, 1000);  // only bins 5 and 6
    EXPECT_EQ(z.first, 5);
    EXPECT_EQ(z.last, 6);
    EXPECT_LT(interface_slip_zone(s, 100, 6.0, 200, 1000).first, 0);  // nothing reaches 6 m there
    // one sense: up-dip (negative) only bin 6; down-dip bins 3, 5, 8
    z = interface_slip_zone(s, 100, 1.0, 200, 1000, SlipSense::up_dip);
    EXPECT_EQ(z.first, 6);
    EXPECT_EQ(z.last, 6);
    EXPECT_DOUBLE_EQ(z.max_abs, 5.0);  // of either sense, whatever the zone's
    z = interface_slip_zone(s, 100, 1.0, 200, 1000, SlipSense::down_dip);
    EXPECT_EQ(z.first, 3);
    EXPECT_EQ(z.last, 8);
    EXPECT_LT(interface_slip_zone(s, 100, 5.5, 0, 1000, SlipSense::up_dip).first, 0);
    // far fields of 200 m: bins 0, 1 and 8, 9
    const InterfaceSlipFarField far = interface_slip_far_field(s, 100, 200);
    EXPECT_DOUBLE_EQ(far.footwall_mean, 4.6);
    EXPECT_DOUBLE_EQ(far.hanging_wall_mean, 1.3);
    EXPECT_NEAR(far.noise, std::sqrt((2 * 4.4 * 4.4 + 2 * 1.2 * 1.2) / 2), 1e-12);
}

TEST(InterfaceSlip, CommandWritesTheRunsProfilesAndRefusesBadInput)
{
    TempDir dir;
    InterfaceSlipCommandOptions o;
    o.quiet = true;
    o.run_dir = (dir.path() / "absent").string();
    EXPECT_EQ(interface_slip_command(o), ExitStatus::bad_input);
    const fs::path run = dir.path() / "run";
    fs::create_directories(run / "snapshots");
    fs::create_directories(run / "frames");
    o.run_dir = run.string();
    EXPECT_EQ(interface_slip_command(o), ExitStatus::bad_input);  // no frames

    const SceneSpec spec =
        read_scene(std::string(STRATADEM_SOURCE_DIR) + "/experiments/fault_fold/flexural_slip_weak_growth.toml");
    write_file_atomically((run / "config.resolved.toml").string(), to_toml(spec));
    Provenance p;
    p.scene_name = "synthetic";
    const Frame f = layered_pack(spec.fault_fold.width, 600, 10, 200);
    write_snapshot((run / "snapshots/snap_0000.h5").string(), f, p);
    EXPECT_EQ(interface_slip_command(o), ExitStatus::bad_input);  // one entry
    // two frames: interface 0|1 slips 2 m, then 3 m more, only where 2500 < x < 3500 (the fault is at x 3125)
    Frame g = f, h = f;
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.layer[i] >= 1 && f.x[i] > 2500 && f.x[i] < 3500) g.x[i] += 2.0, h.x[i] += 5.0;
    g.slip = 25;
    h.slip = 50;
    write_snapshot((run / "frames/frame_0000.h5").string(), g, p);
    write_snapshot((run / "snapshots/snap_0001.h5").string(), h, p);
    o.bin_width_m = 0;
    EXPECT_EQ(interface_slip_command(o), ExitStatus::bad_input);
    o.bin_width_m = 100;
    o.threshold_m = -1;
    EXPECT_EQ(interface_slip_command(o), ExitStatus::bad_input);
    EXPECT_FALSE(fs::exists(run / interface_slip_file_name));
    o.threshold_m = 1;
    ::testing::internal::CaptureStdout();
    ASSERT_EQ(interface_slip_command(o), ExitStatus::done);
    ::testing::internal::GetCapturedStdout();
    std::ifstream in(run / interface_slip_file_name);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["format"], interface_slip_format);
    EXPECT_EQ(j["entries"].size(), 3u);
    ASSERT_EQ(j["snapshots"].size(), 2u);
    const auto& last = j["snapshots"][1]["interfaces"];
    ASSERT_EQ(last.size(), 2u);
    const auto& i0 = last[0];
    EXPECT_EQ(i0["lower_layer"], 0);
    EXPECT_NEAR(i0["max_abs_slip_m"].get<double>(), 5.0, 1e-9);
    EXPECT_NEAR(i0["footwall_far_slip_m"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(i0["down_dip_slip_m"].get<double>(), 5.0, 1e-9);  // the upper layer towards +x
    EXPECT_NEAR(i0["up_dip_slip_m"].get<double>(), 0.0, 1e-9);
    // the summaries as the ensembles read them back
    const std::vector<InterfaceSlipSummary> sums = read_interface_slip_file((run / interface_slip_file_name).string());
    ASSERT_EQ(sums.size(), 2u);
    EXPECT_DOUBLE_EQ(sums[1].slip_m, 50.0);
    EXPECT_EQ(sums[1].interfaces, 2);
    const auto& js = j["snapshots"][1]["summary"];
    EXPECT_DOUBLE_EQ(sums[1].down_dip_m, js["down_dip_slip_median_m"].get<double>());
    // the medians of the two interfaces (the file's lengths are to 0.1 mm); i0's up-dip slip is 0
    EXPECT_NEAR(sums[1].down_dip_m, 0.5 * (5.0 + last[1]["down_dip_slip_m"].get<double>()), 1e-4);
    EXPECT_NEAR(sums[1].up_dip_m, 0.5 * last[1]["up_dip_slip_m"].get<double>(), 1e-4);
    EXPECT_NEAR(sums[1].footwall_slide_m, 0.0, 1e-9);
    EXPECT_THROW(interface_slip_summaries_from_json(nlohmann::json{{"format", "other"}}), std::invalid_argument);
    EXPECT_THROW(read_interface_slip_file((run / "absent.json").string()), std::runtime_error);
    // the zone: the bins of the moved block (its edges are within a fit radius of a bin edge)
    EXPECT_NEAR(i0["zone"]["x0_m"].get<double>(), 2500.0, 100.0);
    EXPECT_NEAR(i0["zone"]["x1_m"].get<double>(), 3500.0, 100.0);
    // 1|2 moved as one: no slip, but within a fit radius (40 m) of the block's edges, where the cut through
    // every layer puts both sides' fits across a step (the measure is not meant for a fault zone)
    const auto& s1 = last[1]["slip_m"];
    ASSERT_EQ(s1.size(), 63u);
    for (std::size_t b = 0; b < s1.size(); ++b) {
        const double x0 = 100.0 * b, x1 = x0 + 100;
        if (x1 <= 2500 - 40 || (x0 >= 2500 + 40 && x1 <= 3500 - 40) || x0 >= 3500 + 40) {
            EXPECT_NEAR(s1[b].get<double>(), 0.0, 1e-9) << "bin " << b;
        }
    }
}
