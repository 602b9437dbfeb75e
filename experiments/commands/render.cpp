//! \file render.cpp  Re-renders the snapshots of a run directory.
#include "experiments/commands/render.hpp"

#include "core/render/render.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/snapshot_io.hpp"
#include "experiments/scenes/fault_fold.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

ExitStatus fail(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem render: error: %s\n", message.c_str());
    return status;
}

//! snapshots/snap_*.h5 of a run directory, sorted by name (= by snapshot number).
std::vector<fs::path> snapshot_files(const fs::path& run_dir)
{
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(run_dir / "snapshots", ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_regular_file(ec) && name.rfind("snap_", 0) == 0 && entry.path().extension() == ".h5")
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

//! Grows the window in `o` to hold every disc of `f`.
void extend_window(RenderOptions& o, const Frame& f)
{
    for (std::size_t i = 0; i < f.x.size() && i < f.radius.size() && i < f.y.size(); ++i) {
        o.x_min = std::min(o.x_min, f.x[i] - f.radius[i]);
        o.x_max = std::max(o.x_max, f.x[i] + f.radius[i]);
        o.y_min = std::min(o.y_min, f.y[i] - f.radius[i]);
        o.y_max = std::max(o.y_max, f.y[i] + f.radius[i]);
    }
}

//! The figure options a run's own figures have (title, and the overlays asked for), from the scene
//! recorded in a snapshot's provenance. A snapshot without a readable configuration (written by another
//! program, or one whose keys have since changed) is titled with its scene name and has no overlays.
RenderOptions options_of_run(const fs::path& snapshot, const RenderCommandOptions& options)
{
    const Provenance prov = read_provenance(snapshot.string());
    RenderOptions ro;
    ro.scene = prov.scene_name;
    if (prov.resolved_config.empty()) return ro;
    try {
        const SceneSpec spec = parse_scene(prov.resolved_config, snapshot.string() + " (its resolved_config)");
        if (spec.fault_fold.enabled) return fault_fold_figure_options(spec, options.fault_trace, options.sea_level);
        ro.scene = spec.name;
    } catch (const std::exception& err) {
        if (options.fault_trace || options.sea_level)
            std::fprintf(stderr, "stratadem render: no overlays: %s\n", err.what());
    }
    return ro;
}

}  // namespace

ExitStatus render_run_directory(const RenderCommandOptions& options)
{
    const fs::path run_dir(options.run_dir);
    std::error_code ec;
    if (!fs::is_directory(run_dir, ec))
        return fail(ExitStatus::bad_input, "run directory '" + options.run_dir + "' does not exist");
    const auto files = snapshot_files(run_dir);
    if (files.empty())
        return fail(ExitStatus::bad_input,
                    "no snapshots (snapshots/snap_NNNN.h5) in run directory '" + options.run_dir + "'");

    RenderOptions ro;
    try {
        ro = options_of_run(files.front(), options);
    } catch (const std::exception& err) {
        return fail(ExitStatus::bad_input, err.what());
    }
    ro.legend = options.legend;
    ro.width_px = options.width_px;
    ro.svg = options.svg;
    ro.broken_bonds = options.broken_bonds;
    ro.bodies = options.basement;
    // first pass: one window for all figures (frames are read again below, one at a time, to bound memory)
    ro.x_min = ro.y_min = std::numeric_limits<double>::infinity();
    ro.x_max = ro.y_max = -ro.x_min;
    try {
        for (const auto& file : files) extend_window(ro, read_snapshot(file.string()));
    } catch (const std::exception& err) {
        return fail(ExitStatus::bad_input, err.what());
    }
    if (!(ro.x_max > ro.x_min))
        return fail(ExitStatus::bad_input, "the snapshots of '" + options.run_dir + "' hold no particles");
    const double pad = 0.02 * std::max(ro.x_max - ro.x_min, ro.y_max - ro.y_min);
    ro.x_min -= pad, ro.x_max += pad, ro.y_min -= pad, ro.y_max += pad;

    const fs::path figures = options.out.empty() ? run_dir / "figures" : fs::path(options.out);
    fs::create_directories(figures, ec);
    if (ec) return fail(ExitStatus::failed, "cannot create '" + figures.string() + "': " + ec.message());
    for (const auto& file : files) {
        const std::string png = (figures / file.filename().replace_extension(".png")).string();
        Frame frame;
        try {
            frame = read_snapshot(file.string());
        } catch (const std::exception& err) {
            return fail(ExitStatus::bad_input, err.what());
        }
        try {
            render_frame(frame, png, ro);
        } catch (const std::invalid_argument& err) {
            return fail(ExitStatus::bad_input, file.string() + ": " + err.what());
        } catch (const std::exception& err) {
            return fail(ExitStatus::failed, err.what());
        }
        std::printf("%s\n", png.c_str());
        if (ro.svg) std::printf("%s\n", svg_path_for(png).c_str());
        std::fflush(stdout);
    }
    return ExitStatus::done;
}

}  // namespace stratadem
