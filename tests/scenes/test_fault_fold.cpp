// The fault-fold experiment end to end on a small, coarse section of
// experiments/fault_fold/flexural_slip_weak_growth.toml: the hanging wall moves exactly down the
// dip, runs are bit-reproducible (and seed-dependent), the run directory holds what it should,
// and bad input exits with status 2 leaving nothing behind.
#include "core/io/provenance.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/snapshot_io.hpp"
#include "experiments/scenes/fault_fold.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kScene = "experiments/fault_fold/flexural_slip_weak_growth.toml";

const std::vector<std::string>& kOverrides = testing::small_fault_fold_overrides();

std::vector<std::string> run_args(const std::string& out, const std::vector<std::string>& extra = {},
                                  const std::vector<std::string>& overrides = kOverrides)
{
    std::vector<std::string> args{"run", testing::source_path(kScene)};
    for (const auto& o : overrides) {
        args.push_back("--set");
        args.push_back(o);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back("--out");
    args.push_back(out);
    args.push_back("--quiet");
    return args;
}

struct Kinematic {
    double x, y;
    int body;
};

std::map<std::int64_t, Kinematic> kinematic_by_id(const Engine& e)
{
    const HostState h = to_host(e.state());
    std::map<std::int64_t, Kinematic> out;
    for (int i = 0; i < h.n; ++i)
        if (h.body(i) >= 0) out[h.id(i)] = {h.x(i, 0), h.x(i, 1), h.body(i)};
    return out;
}

TEST(FaultFold, HangingWallMovesExactlyDownDip)
{
    const SceneSpec spec = read_scene(testing::source_path(kScene), kOverrides);
    ASSERT_EQ(spec.fault_fold.resolution, Resolution::coarse);
    ASSERT_DOUBLE_EQ(spec.fault_fold.dip, 70.0);
    ASSERT_TRUE(spec.fault_fold.hanging_wall_right);
    Scene scene = build_fault_fold(spec);
    const FaultFoldGeometry g = fault_fold_geometry(spec);
    const auto before = kinematic_by_id(*scene.engine);
    const std::vector<WallSegment> walls_before = scene.engine->walls();
    int n_foot = 0, n_hang = 0;
    for (const auto& [id, k] : before) (k.body == g.footwall ? n_foot : n_hang)++;
    ASSERT_GT(n_foot, 5);
    ASSERT_GT(n_hang, 5);

    TempDir tmp;
    RunDirectory dir(tmp / "run", spec.resolved_toml);
    const Provenance prov = make_provenance(spec.seed, spec.name, spec.resolved_toml, "test_fault_fold");
    run_fault_fold(scene, dir, prov, true);
    const Engine& e = *scene.engine;

    // the hanging-wall body: parallel to (cos 70, -sin 70), pointing down-dip, about 8 m long
    const double dip = 70.0 * M_PI / 180.0, ux = std::cos(dip), uy = -std::sin(dip);
    const Body& hw = e.bodies()[g.hanging_wall];
    const double len = std::hypot(hw.dx, hw.dy);
    EXPECT_NEAR(len, 8.0, 0.1);
    char cross[32];
    std::snprintf(cross, sizeof cross, "%.3g", std::abs(hw.dx * uy - hw.dy * ux) / len);
    RecordProperty("slip_vector_cross_relative", cross);
    EXPECT_LE(std::abs(hw.dx * uy - hw.dy * ux), 1e-12 * len)
        << "displacement (" << hw.dx << ", " << hw.dy << ") is not along the dip";
    EXPECT_GT(hw.dx * ux + hw.dy * uy, 0.0) << "the hanging wall moved up-dip";
    const Body& fw = e.bodies()[g.footwall];
    EXPECT_EQ(fw.dx, 0.0);
    EXPECT_EQ(fw.dy, 0.0);

    // every kinematic particle: hanging wall moved by exactly the body's displacement, footwall not at all
    const auto after = kinematic_by_id(e);
    ASSERT_EQ(after.size(), before.size());
    for (const auto& [id, k0] : before) {
        const auto it = after.find(id);
        ASSERT_NE(it, after.end()) << "kinematic particle " << id << " lost";
        const Kinematic& k1 = it->second;
        ASSERT_EQ(k1.body, k0.body);
        if (k0.body == g.hanging_wall) {
            EXPECT_NEAR(k1.x - k0.x, hw.dx, 1e-9) << "hanging-wall particle " << id;
            EXPECT_NEAR(k1.y - k0.y, hw.dy, 1e-9) << "hanging-wall particle " << id;
        } else {
            EXPECT_EQ(k1.x, k0.x) << "footwall particle " << id << " moved";
            EXPECT_EQ(k1.y, k0.y) << "footwall particle " << id << " moved";
        }
    }
    // and the walls: the right (hanging-wall side) one moved with the body, the left one not
    const std::vector<WallSegment>& walls = e.walls();
    ASSERT_EQ(walls.size(), walls_before.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const double ex = walls[w].body == g.hanging_wall ? hw.dx : 0.0;
        const double ey = walls[w].body == g.hanging_wall ? hw.dy : 0.0;
        EXPECT_NEAR(walls[w].ax - walls_before[w].ax, ex, 1e-9) << "wall " << w;
        EXPECT_NEAR(walls[w].ay - walls_before[w].ay, ey, 1e-9) << "wall " << w;
        EXPECT_NEAR(walls[w].bx - walls_before[w].bx, ex, 1e-9) << "wall " << w;
        EXPECT_NEAR(walls[w].by - walls_before[w].by, ey, 1e-9) << "wall " << w;
    }
    EXPECT_EQ(walls[1].body, g.hanging_wall);
    EXPECT_EQ(walls[0].body, -1);
}

TEST(FaultFold, RunIsBitReproducibleAndSeedDependent)
{
    TempDir tmp;
    const std::string log = tmp / "runs.log";
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "a"), log), 0) << "see " << log;
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "b"), log), 0);
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "c", {"--seed", "2"}), log), 0);

    const auto snaps_a = testing::files_with_suffix(tmp / "a/snapshots", ".h5");
    const auto snaps_b = testing::files_with_suffix(tmp / "b/snapshots", ".h5");
    const auto snaps_c = testing::files_with_suffix(tmp / "c/snapshots", ".h5");
    ASSERT_GE(snaps_a.size(), 2u);
    ASSERT_EQ(snaps_a.size(), snaps_b.size());
    ASSERT_FALSE(snaps_c.empty());

    // every snapshot, the final one included, identical bit for bit
    for (std::size_t k = 0; k < snaps_a.size(); ++k) {
        const Frame fa = read_snapshot(snaps_a[k]), fb = read_snapshot(snaps_b[k]);
        EXPECT_EQ(fs::path(snaps_a[k]).filename(), fs::path(snaps_b[k]).filename());
        const auto diff = testing::differing_arrays(fa, fb);
        std::string names;
        for (const auto& d : diff) names += d + " ";
        EXPECT_TRUE(diff.empty()) << fs::path(snaps_a[k]).filename() << " differs in: " << names;
    }
    const Frame final_a = read_snapshot(snaps_a.back()), final_c = read_snapshot(snaps_c.back());
    EXPECT_NEAR(final_a.slip, 8.0, 0.1);
    EXPECT_GT(final_a.bond_a.size(), 0u) << "the flexural-slip cover should be bonded";
    // a different seed: a different pack, so different final positions
    EXPECT_FALSE(testing::same_bits(final_a.x, final_c.x) && testing::same_bits(final_a.y, final_c.y))
        << "--seed 2 gave the same final positions as seed 1";
    EXPECT_EQ(read_provenance(snaps_c.back()).seed, 2u);
    EXPECT_EQ(read_provenance(snaps_a.back()).seed, 1u);
}

TEST(FaultFold, RunDirectoryContents)
{
    TempDir tmp;
    const std::string out = tmp / "run";
    ASSERT_EQ(testing::run_stratadem(run_args(out), tmp / "run.log"), 0);
    EXPECT_TRUE(fs::is_regular_file(out + "/config.resolved.toml"));
    EXPECT_TRUE(fs::is_regular_file(out + "/log.txt"));
    EXPECT_GT(fs::file_size(out + "/log.txt"), 0u);
    EXPECT_TRUE(fs::is_regular_file(out + "/snapshots.xdmf"));
    // pregrowth, 4 m and 8 m of slip
    const auto snaps = testing::files_with_suffix(out + "/snapshots", ".h5");
    EXPECT_GE(snaps.size(), 3u);
    const auto figs = testing::files_with_suffix(out + "/figures", ".png");
    EXPECT_GE(figs.size(), 1u);
    for (const auto& f : figs) {
        std::ifstream in(f, std::ios::binary);
        char magic[8] = {};
        in.read(magic, 8);
        EXPECT_EQ(std::string(magic + 1, 3), "PNG") << f;
    }
    // the xdmf indexes every snapshot
    std::ifstream xin(out + "/snapshots.xdmf");
    const std::string xdmf((std::istreambuf_iterator<char>(xin)), std::istreambuf_iterator<char>());
    for (const auto& s : snaps) EXPECT_NE(xdmf.find(fs::path(s).filename().string()), std::string::npos) << s;
    // the resolved configuration reads back to the run's overrides
    const SceneSpec resolved = read_scene(out + "/config.resolved.toml");
    EXPECT_DOUBLE_EQ(resolved.fault_fold.width, 1500.0);
    EXPECT_DOUBLE_EQ(resolved.fault_fold.slip, 8.0);
    EXPECT_EQ(resolved.fault_fold.resolution, Resolution::coarse);
    // no staging folder left beside it
    std::size_t entries = 0;
    for (const auto& e : fs::directory_iterator(tmp.path())) entries += e.path().filename() != "run.log";
    EXPECT_EQ(entries, 1u);
}

//! Layer ids and bonds of the pregrowth snapshot (the first one) of a run directory.
Frame pregrowth_snapshot(const std::string& out)
{
    const auto snaps = testing::files_with_suffix(out + "/snapshots", ".h5");
    if (snaps.empty()) throw std::runtime_error("no snapshot in " + out);
    return read_snapshot(snaps.front());
}

int top_layer(const Frame& f)
{
    int top = -1;
    for (std::size_t i = 0; i < f.layer.size(); ++i)
        if (f.body[i] < 0) top = std::max(top, f.layer[i]);
    return top;
}

TEST(FaultFold, ThinTopLayerJoinsTheLayerBelowOnlyWhenAskedTo)
{
    // a 750 m cover of 220 m layers settles to about 727 m, some 67 m above the base of layer 3
    TempDir tmp;
    std::vector<std::string> thin = kOverrides, merged;
    thin.push_back("fault_fold.height=750");
    merged = thin;
    merged.push_back("fault_fold.merge_top_sliver=true");
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "keep", {}, thin), tmp / "keep.log"), 0);
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "merge", {}, merged), tmp / "merge.log"), 0);
    const Frame keep = pregrowth_snapshot(tmp / "keep"), merge = pregrowth_snapshot(tmp / "merge");
    ASSERT_EQ(keep.x.size(), merge.x.size());
    EXPECT_TRUE(testing::same_bits(keep.y, merge.y)) << "the pack before bonding must not change";
    EXPECT_EQ(top_layer(keep), 3);
    EXPECT_EQ(top_layer(merge), 2);
    // within-layer bonds (flexural slip) now also join the old top layer to the one below
    EXPECT_GT(merge.bond_a.size(), keep.bond_a.size());
    const std::string log = read_text_file(tmp / "merge/log.txt");
    EXPECT_NE(log.find("top layer 3 ("), std::string::npos) << log;
    EXPECT_NE(log.find("join layer 2 before bonding"), std::string::npos) << log;
    EXPECT_NE(log.find("bonded blocks of 5+ elements: "), std::string::npos) << log;
    EXPECT_EQ(read_text_file(tmp / "keep/log.txt").find("elements join layer"), std::string::npos);
    EXPECT_TRUE(read_scene(tmp / "merge/config.resolved.toml").fault_fold.merge_top_sliver);
}

TEST(FaultFold, SettlingStoppedByItsTimeBoundSaysSo)
{
    // 10 s of settling (the small overrides) leaves the pack moving; a speed criterion of 100 m/s does not
    TempDir tmp;
    std::vector<std::string> loose = kOverrides;
    loose.push_back("fault_fold.settle_max_speed=100");
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "short"), tmp / "short.log"), 0);
    ASSERT_EQ(testing::run_stratadem(run_args(tmp / "loose", {}, loose), tmp / "loose.log"), 0);
    const std::string log = read_text_file(tmp / "short/log.txt");
    EXPECT_NE(log.find("stopped at the bound of 10 s with "), std::string::npos) << log;
    EXPECT_NE(log.find(" free elements still faster than 0.02 m/s"), std::string::npos) << log;
    EXPECT_NE(log.find("a longer fault_fold.settle_time"), std::string::npos) << log;
    const std::string loose_log = read_text_file(tmp / "loose/log.txt");
    EXPECT_NE(loose_log.find("settle: "), std::string::npos) << loose_log;
    EXPECT_EQ(loose_log.find("stopped at the bound"), std::string::npos) << loose_log;
}

TEST(FaultFold, BadInputExitsTwoAndLeavesNoRunDirectory)
{
    TempDir tmp;
    const std::string log = tmp / "bad.log";
    std::vector<std::string> unknown = kOverrides, fine = kOverrides;
    unknown.push_back("fault_fold.no_such_key=1");
    fine[0] = "fault_fold.resolution=fine";
    EXPECT_EQ(testing::run_stratadem(run_args(tmp / "unknown", {}, unknown), log), 2);
    EXPECT_EQ(testing::run_stratadem(run_args(tmp / "fine", {}, fine), log), 2);
    for (const auto& e : fs::directory_iterator(tmp.path()))
        EXPECT_EQ(e.path().filename(), "bad.log") << "left behind: " << e.path();
    // the messages name the key
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("no_such_key"), std::string::npos) << text;
    EXPECT_NE(text.find("resolution"), std::string::npos) << text;
}

}  // namespace
}  // namespace stratadem
