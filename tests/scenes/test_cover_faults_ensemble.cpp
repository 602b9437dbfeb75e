// `stratadem ensemble` traces the cover faults of its finished members once: a member whose pack is cut by a
// block sliding down a 60 degree plane gets its cover_faults.json and the ensemble the cover-fault rows; a rerun
// measures nothing again; --no-cover-faults measures nothing and gives no such rows.
#include "core/io/atomic_file.hpp"
#include "core/io/snapshot_io.hpp"
#include "core/scene/scene_reader.hpp"
#include "repro/cover_faults_run.hpp"
#include "repro/metrics_file.hpp"
#include "tests/support/layered_pack.hpp"
#include "tests/support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::contains;
using testing::TempDir;

//! A finished, analysed member of `scene` with seed 1 in `dir`: its configuration, a log ending "done:", a
//! metrics.json with entries at 200 and 250 m, and a layered pack at 200 m, cut at 225 and 250 m of slip.
void write_member(const std::string& scene, const fs::path& dir)
{
    fs::create_directories(dir / "snapshots");
    fs::create_directories(dir / "frames");
    const SceneSpec spec = read_scene(scene, {}, 1);
    write_file_atomically((dir / "config.resolved.toml").string(), spec.resolved_toml);
    std::ofstream(dir / "log.txt") << "done: synthetic\n";
    RunMetrics m;
    m.run_dir = dir.string();
    m.scene = scene;
    for (const double slip : {200.0, 250.0}) {
        MetricsEntry e;
        e.slip_m = slip;
        e.snapshot = true;
        m.entries.push_back(e);
    }
    write_metrics_file((dir / metrics_file_name).string(), m);
    Provenance p;
    p.scene_name = "synthetic";
    Frame f = testing::layered_pack(spec.fault_fold.width, 1200, 10, 200);
    f.slip = 200;
    write_snapshot((dir / "snapshots/snap_0000.h5").string(), f, p);
    Frame g = testing::slid_down_plane(f, 3000, 1200, 60, 10), h = testing::slid_down_plane(f, 3000, 1200, 60, 20);
    g.slip = 225, h.slip = 250;
    write_snapshot((dir / "frames/frame_0000.h5").string(), g, p);
    write_snapshot((dir / "snapshots/snap_0001.h5").string(), h, p);
}

TEST(CoverFaultsEnsemble, MembersAreMeasuredOnceAndGiveTheCoverFaultRows)
{
    TempDir tmp("stratadem-cover-faults-ensemble");
    const std::string scene = testing::source_path("experiments/fault_fold/frictional_cohesive_weak_growth.toml");
    const std::string a = tmp / "a", b = tmp / "b";
    write_member(scene, fs::path(a) / "members/seed-1");
    write_member(scene, fs::path(b) / "members/seed-1");
    const auto [status, text] =
        testing::run_stratadem_capture({"ensemble", scene, "--seeds", "1", "--out", a}, tmp / "out.txt");
    ASSERT_EQ(status, 0) << text;
    EXPECT_TRUE(contains(text, "ensemble: seed 1: cover faults at 1 snapshots")) << text;
    const std::string file = a + "/members/seed-1/" + cover_faults_file_name;
    ASSERT_TRUE(fs::is_regular_file(file));
    const std::vector<CoverFaultsSummary> sums = read_cover_faults_file(file);
    ASSERT_EQ(sums.size(), 1u);
    EXPECT_EQ(sums[0].main_sense, "synthetic");
    const std::string ensemble_json = testing::read_text_file(a + "/ensemble.json");
    const auto e = nlohmann::json::parse(ensemble_json);
    EXPECT_TRUE(e["definitions"].contains("cover_fault_main_dip_deg"));
    const auto& at250 = e["at_slip"][0]["metrics"];
    EXPECT_EQ(at250["cover_fault_main_dip_deg"]["values"][0].get<double>(), sums[0].main_dip_deg);
    EXPECT_EQ(at250["cover_faults_synthetic_n"]["values"][0].get<double>(), sums[0].synthetic);
    EXPECT_EQ(e["at_slip"][1]["metrics"]["cover_fault_main_dip_deg"]["n"], 0);  // nothing near 500 m

    const auto written = fs::last_write_time(file);
    const auto [status2, text2] =
        testing::run_stratadem_capture({"ensemble", scene, "--seeds", "1", "--out", a}, tmp / "out2.txt");
    ASSERT_EQ(status2, 0) << text2;
    EXPECT_FALSE(contains(text2, "cover faults at")) << text2;
    EXPECT_EQ(fs::last_write_time(file), written);
    EXPECT_EQ(testing::read_text_file(a + "/ensemble.json"), ensemble_json);

    const auto [status3, text3] = testing::run_stratadem_capture(
        {"ensemble", scene, "--seeds", "1", "--out", b, "--no-cover-faults"}, tmp / "out3.txt");
    ASSERT_EQ(status3, 0) << text3;
    EXPECT_FALSE(fs::exists(fs::path(b) / "members/seed-1" / cover_faults_file_name));
    EXPECT_FALSE(contains(testing::read_text_file(b + "/ensemble.json"), "cover_fault"));
}

}  // namespace
}  // namespace stratadem
