//! \file fault_fold_state.cpp  Making and restoring the cached start of a fault stage.
#include "bench/fault_fold_state.hpp"

#include "core/scene/scene_reader.hpp"
#include "core/io/text_file.hpp"
#include "experiments/scenes/fault_fold.hpp"
#include "experiments/scenes/run_checkpoint.hpp"
#include "experiments/scenes/scene_run.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "repro/ensemble.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace stratadem::bench {
namespace {

namespace fs = std::filesystem;

// The cached run goes this far: past the first checkpoint, before the first growth deposition
// (growth_interval is 50 m at paper resolution, more when coarser).
constexpr double kCachedSlip = 4.0;           // m
constexpr double kCheckpointEverySlip = 2.0;  // m

//! A finished run: its log's last line is "done: ..." (the test `stratadem ensemble` uses too).
bool finished(const fs::path& run)
{
    return log_ends_with_done((run / "log.txt").string());
}

void make_run(const fs::path& run, const std::string& resolution)
{
    std::error_code ec;
    fs::remove_all(run, ec);  // an unfinished run from an interrupted bench: start again
    fs::create_directories(run.parent_path(), ec);
    std::fprintf(stderr, "FaultFold/%s: making the cached fault-stage state in %s (once)\n", resolution.c_str(),
                 run.string().c_str());
    SceneRunRequest o;
    o.scene_file = fault_fold_scene_file();
    o.overrides = {"fault_fold.resolution=" + resolution, "fault_fold.slip=" + std::to_string(kCachedSlip),
                   "output.checkpoint_every_slip=" + std::to_string(kCheckpointEverySlip)};
    o.out = run.string();
    o.command_line = "stratadem_bench (FaultFold/" + resolution + " cache)";
    if (run_scene(o) != ExitStatus::done || !finished(run))
        throw std::runtime_error("FaultFold/" + resolution + ": the run that makes the cached state in " +
                                 run.string() + " did not finish (see its log.txt)");
}

}  // namespace

std::string fault_fold_scene_file()
{
    return (fs::path(STRATADEM_SOURCE_DIR) / "experiments/fault_fold/flexural_slip_weak_growth.toml").string();
}

Scene fault_fold_state(const std::string& resolution, const std::string& cache_dir)
{
    const fs::path run = fs::path(cache_dir) / ("fault_fold_" + resolution);
    if (!finished(run)) make_run(run, resolution);
    const std::string config = (run / "config.resolved.toml").string();
    const std::string recorded = read_text_file(config);
    Scene scene = build_fault_fold(read_scene(config));
    std::vector<std::string> rejected;
    const LoadedCheckpoint ckpt = load_newest_checkpoint(run.string(), recorded, rejected);
    RunDirectory dir(run.string(), RunDirectory::Reopen{});
    dir.set_slip_as_time(true);  // a fault-fold run
    restore_run(scene, dir, ckpt.data);
    return scene;
}

}  // namespace stratadem::bench
