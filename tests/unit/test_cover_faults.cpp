// Cover faults from incremental strain (repro/cover_faults*): strain fields with bands of known dip and sense
// are traced to their dips and senses; a layer-parallel band, a weak band and a short one are no faults; a
// pack cut by a block sliding down a 60 degree plane gives one synthetic fault of that dip through the command,
// in the growth strata alone with --growth.
#include "core/io/atomic_file.hpp"
#include "core/io/snapshot_io.hpp"
#include "core/io/text_file.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/commands/cover_faults.hpp"
#include "repro/cover_faults.hpp"
#include "repro/cover_faults_run.hpp"
#include "tests/support/layered_pack.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

namespace fs = std::filesystem;
using namespace stratadem;
using stratadem::testing::layered_pack;
using stratadem::testing::slid_down_plane;
using stratadem::testing::TempDir;

namespace {

constexpr double kPi = 3.14159265358979323846;

//! Particles of radius 5 m on a 10 m grid over [0, 6000] x [0, 2000], γ = gamma(x, y).
StrainField grid_field(const std::function<double(double x, double y)>& gamma)
{
    StrainField f;
    std::int64_t id = 0;
    for (double y = 5; y < 2000; y += 10)
        for (double x = 5; x < 6000; x += 10) {
            f.id.push_back(id++);
            f.x0.push_back(x), f.y0.push_back(y), f.x.push_back(x), f.y.push_back(y), f.r.push_back(5);
            f.gamma.push_back(gamma(x, y)), f.dilatation.push_back(0), f.neighbours.push_back(8);
        }
    return f;
}

//! Distance of (x, y) from the line through (x0, y0) rising at `dip` degrees towards -x (towards_minus_x) or +x.
double from_line(double x, double y, double x0, double y0, double dip, bool towards_minus_x)
{
    const double c = std::cos(dip * kPi / 180), s = std::sin(dip * kPi / 180);
    const double dx = (towards_minus_x ? -c : c), dy = s;  // unit direction up the line
    return std::fabs((x - x0) * dy - (y - y0) * dx);
}

//! A fault-fold run directory (frictional-cohesive scene) with empty snapshots/ and frames/; the scene.
SceneSpec make_run_dir(const fs::path& run)
{
    fs::create_directories(run / "snapshots");
    fs::create_directories(run / "frames");
    const SceneSpec spec =
        read_scene(std::string(STRATADEM_SOURCE_DIR) + "/experiments/fault_fold/frictional_cohesive_weak_growth.toml");
    write_file_atomically((run / "config.resolved.toml").string(), to_toml(spec));
    return spec;
}

Provenance synthetic_provenance()
{
    Provenance p;
    p.scene_name = "synthetic";
    return p;
}

//! `f` cut by the block right of a plane dipping 60 degrees towards +x from (3000, 1200) down, slid 10 m down it
//! at 25 m of slip (frame 0) and 20 m at 50 m (snapshot 1).
void write_slid_block(const fs::path& run, const Frame& f)
{
    auto moved = [&](double d, double slip) {
        Frame g = slid_down_plane(f, 3000, 1200, 60, d);
        g.slip = slip;
        return g;
    };
    write_snapshot((run / "frames/frame_0000.h5").string(), moved(10, 25), synthetic_provenance());
    write_snapshot((run / "snapshots/snap_0001.h5").string(), moved(20, 50), synthetic_provenance());
}

}  // namespace

TEST(CoverFaults, BandsAreTracedToTheirDipAndSense)
{
    // a synthetic band (descending towards +x, the hanging wall) at 70 degrees from the base to the top, and an
    // antithetic one at 60 degrees from 800 m up
    const StrainField f = grid_field([](double x, double y) {
        if (from_line(x, y, 3000, 0, 70, true) < 30) return 1.0;
        if (y > 800 && from_line(x, y, 3600, 800, 60, false) < 30) return 0.8;
        return 0.01;
    });
    const CoverFaults cf = cover_fault_traces(f, CoverFaultOptions{});
    EXPECT_DOUBLE_EQ(cf.threshold, 0.1);  // 5 x the median 0.01 is less than gamma_min
    EXPECT_DOUBLE_EQ(cf.bin_width, 25.0);
    EXPECT_DOUBLE_EQ(cf.slab_height, 50.0);
    ASSERT_EQ(cf.traces.size(), 2u);
    const CoverFaultTrace& main = cf.traces[0];  // the taller, stronger band first
    EXPECT_EQ(main.sense, FaultSense::synthetic);
    EXPECT_NEAR(main.dip_deg, 70.0, 1.0);
    EXPECT_NEAR(main.near_surface_dip_deg, 70.0, 1.5);
    EXPECT_LT(main.y_bottom, 100.0);
    EXPECT_LT(main.top_depth_m, 100.0);  // reaches the top
    EXPECT_NEAR(main.x_top, 3000 - main.y_top / std::tan(70 * kPi / 180), 15.0);
    const CoverFaultTrace& anti = cf.traces[1];
    EXPECT_EQ(anti.sense, FaultSense::antithetic);
    EXPECT_NEAR(anti.dip_deg, 60.0, 1.5);
    EXPECT_NEAR(anti.y_bottom, 800.0, 60.0);
    EXPECT_LT(anti.top_depth_m, 100.0);
    EXPECT_GT(main.strain, anti.strain);
}

TEST(CoverFaults, LayerParallelWeakAndShortBandsAreNoFaults)
{
    const StrainField flat = grid_field([](double, double y) { return y > 1000 && y < 1060 ? 1.0 : 0.01; });
    const CoverFaults a = cover_fault_traces(flat, CoverFaultOptions{});
    EXPECT_TRUE(a.traces.empty());
    EXPECT_GT(a.wide_runs, 0);  // the band crosses its slabs as runs wider than max_run_width
    const StrainField weak = grid_field([](double x, double y) {
        return from_line(x, y, 3000, 0, 70, true) < 30 ? 0.08 : 0.01;  // below gamma_min = 0.1
    });
    EXPECT_TRUE(cover_fault_traces(weak, CoverFaultOptions{}).traces.empty());
    const StrainField short_band = grid_field([](double x, double y) {
        return y > 1000 && y < 1150 && from_line(x, y, 3000, 1000, 70, true) < 30 ? 1.0 : 0.01;
    });
    EXPECT_TRUE(cover_fault_traces(short_band, CoverFaultOptions{})
                    .traces.empty());  // 150 m (250 m with the smoothing) < 300 m
    CoverFaultOptions low;
    low.min_height = 150;
    EXPECT_EQ(cover_fault_traces(short_band, low).traces.size(), 1u);
    CoverFaultOptions bad;
    bad.min_dip_deg = 90;
    EXPECT_THROW(cover_fault_traces(short_band, bad), std::invalid_argument);
}

TEST(CoverFaults, CommandFindsTheFaultOfABlockSlidingDownAPlane)
{
    TempDir dir;
    CoverFaultsCommandOptions o;
    o.quiet = true;
    o.run_dir = (dir.path() / "absent").string();
    EXPECT_EQ(cover_faults_command(o), ExitStatus::bad_input);
    const fs::path run = dir.path() / "run";
    o.run_dir = run.string();
    const SceneSpec spec = make_run_dir(run);
    const Frame f = layered_pack(spec.fault_fold.width, 1200, 10, 200);
    write_snapshot((run / "snapshots/snap_0000.h5").string(), f, synthetic_provenance());
    EXPECT_EQ(cover_faults_command(o), ExitStatus::bad_input);  // no snapshot with an entry 50 m before it
    // the block right of a plane dipping 60 degrees towards +x, from (3000, 1200) down, slides 20 m down it
    write_slid_block(run, f);
    o.window_m = 0;
    EXPECT_EQ(cover_faults_command(o), ExitStatus::bad_input);
    o.window_m = 50;
    o.min_height_m = -1;
    EXPECT_EQ(cover_faults_command(o), ExitStatus::bad_input);
    EXPECT_FALSE(fs::exists(run / cover_faults_file_name));
    o.min_height_m = 300;
    ::testing::internal::CaptureStdout();
    ASSERT_EQ(cover_faults_command(o), ExitStatus::done);
    ::testing::internal::GetCapturedStdout();
    std::ifstream in(run / cover_faults_file_name);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["format"], cover_faults_format);
    ASSERT_EQ(j["snapshots"].size(), 1u);  // snapshot 1, its strain since snapshot 0 (50 m before)
    const auto& s = j["snapshots"][0];
    EXPECT_DOUBLE_EQ(s["from_slip_m"].get<double>(), 0.0);
    ASSERT_GE(s["traces"].size(), 1u);
    const auto& t = s["traces"][0];
    EXPECT_EQ(t["sense"], "synthetic");
    EXPECT_NEAR(t["dip_deg"].get<double>(), 60.0, 3.0);
    EXPECT_LT(t["top_depth_m"].get<double>(), 200.0);
    const std::vector<CoverFaultsSummary> sums = read_cover_faults_file((run / cover_faults_file_name).string());
    ASSERT_EQ(sums.size(), 1u);
    EXPECT_DOUBLE_EQ(sums[0].slip_m, 50.0);
    EXPECT_EQ(sums[0].synthetic, s["summary"]["synthetic"].get<double>());
    EXPECT_EQ(sums[0].main_sense, "synthetic");
    EXPECT_NEAR(sums[0].main_dip_deg, 60.0, 3.0);
    EXPECT_GE(sums[0].reaching_top, 1);
    EXPECT_NEAR(sums[0].surface_fault_dip_deg, 60.0, 3.0);  // the main fault reaches the top
    // the figure, where a Python with matplotlib and h5py can draw it (the command only warns otherwise)
    if (std::system("/usr/bin/python3 -c 'import matplotlib, h5py' >/dev/null 2>&1") == 0) {
        EXPECT_TRUE(fs::is_regular_file(run / "figures/cover_faults.png"))
            << read_text_file((run / "cover_faults.log").string());
    }
    EXPECT_THROW(cover_faults_summaries_from_json(nlohmann::json{{"format", "other"}}), std::invalid_argument);
    EXPECT_THROW(read_cover_faults_file((run / "absent.json").string()), std::runtime_error);
    EXPECT_EQ(j["strata"], "pregrowth");
    EXPECT_FALSE(fs::exists(run / growth_faults_file_name));
}

TEST(CoverFaults, GrowthOptionTracesTheGrowthStrataAlone)
{
    // the block of the test above, its elements above y = 700 m labelled growth (package 1): --growth traces
    // the fault in them alone, the pregrowth run below them alone
    TempDir dir;
    const fs::path run = dir.path() / "run";
    const SceneSpec spec = make_run_dir(run);
    Frame f = layered_pack(spec.fault_fold.width, 1200, 10, 200);
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.y[i] > 700) f.package[i] = 1;
    write_snapshot((run / "snapshots/snap_0000.h5").string(), f, synthetic_provenance());
    write_slid_block(run, f);
    CoverFaultsCommandOptions o;
    o.quiet = true;
    o.run_dir = run.string();
    o.min_height_m = 300;
    auto traces = [&](bool growth) {
        o.growth = growth;
        ::testing::internal::CaptureStdout();
        EXPECT_EQ(cover_faults_command(o), ExitStatus::done);
        ::testing::internal::GetCapturedStdout();
        std::ifstream in(run / (growth ? growth_faults_file_name : cover_faults_file_name));
        const auto j = nlohmann::json::parse(in);
        EXPECT_EQ(j["strata"], growth ? "growth" : "pregrowth");
        return j["snapshots"][0]["traces"];
    };
    const auto growth = traces(true);
    ASSERT_GE(growth.size(), 1u);
    EXPECT_EQ(growth[0]["sense"], "synthetic");
    EXPECT_NEAR(growth[0]["dip_deg"].get<double>(), 60.0, 3.0);
    EXPECT_GT(growth[0]["y_bottom_m"].get<double>(), 650.0);  // within the growth strata
    EXPECT_LT(growth[0]["top_depth_m"].get<double>(), 200.0);
    const auto pregrowth = traces(false);
    ASSERT_GE(pregrowth.size(), 1u);
    EXPECT_LT(pregrowth[0]["y_top_m"].get<double>(), 750.0);  // below the growth strata
    EXPECT_NEAR(pregrowth[0]["dip_deg"].get<double>(), 60.0, 3.0);
    if (std::system("/usr/bin/python3 -c 'import matplotlib, h5py' >/dev/null 2>&1") == 0) {
        EXPECT_TRUE(fs::is_regular_file(run / "figures/growth_faults.png"))
            << read_text_file((run / "growth_faults.log").string());
    }
}
