//! \file analyse.cpp  Metrics of a fault-fold run directory: metrics.json and strain maps.
#include "experiments/commands/analyse.hpp"

#include "core/scene_reader.hpp"
#include "core/snapshot_io.hpp"
#include "core/strain_map.hpp"
#include "repro/metrics_file.hpp"
#include "repro/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

constexpr double strain_window = 50.0;  //!< m of slip for the incremental-strain fault tip

ExitStatus fail(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem analyse: error: %s\n", message.c_str());
    return status;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& prefix)
{
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file(ec) && name.rfind(prefix, 0) == 0 && e.path().extension() == ".h5")
            out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

struct Source {
    fs::path path;
    bool snapshot = false;
    int index = 0;  //!< NNNN of the file
    Frame frame;
};

std::string relative_to(const fs::path& p, const fs::path& root)
{
    return fs::relative(p, root).generic_string();
}

}  // namespace

ExitStatus analyse_run_directory(const AnalyseOptions& options)
{
    const fs::path run_dir(options.run_dir);
    std::error_code ec;
    if (!fs::is_directory(run_dir, ec))
        return fail(ExitStatus::bad_input, "run directory '" + options.run_dir + "' does not exist");
    if (!(options.threshold_deg > 0 && options.threshold_deg < 90))
        return fail(ExitStatus::bad_input, "--threshold must be between 0 and 90 degrees");
    if (options.breach_persist < 0 || options.breach_persist > 1000)
        return fail(ExitStatus::bad_input, "--breach-persist must be between 0 and 1000 entries (got " +
                                               std::to_string(options.breach_persist) + ")");
    if (!std::isfinite(options.breach_min_offset_m))
        return fail(ExitStatus::bad_input, "--breach-min-offset must be a number of m (< 0: half the layer thickness)");
    if (!(options.breach_torn_depth_m >= 0 && options.breach_torn_depth_m < 1e5))
        return fail(ExitStatus::bad_input, "--breach-torn-depth must be between 0 and 1e5 m (got " +
                                               std::to_string(options.breach_torn_depth_m) + ")");
    const std::vector<fs::path> snaps = files_in(run_dir / "snapshots", "snap_");
    const std::vector<fs::path> frames = files_in(run_dir / "frames", "frame_");
    if (snaps.empty() && frames.empty())
        return fail(ExitStatus::bad_input,
                    "no frames (frames/frame_NNNN.h5) or snapshots (snapshots/snap_NNNN.h5) in run directory '" +
                        options.run_dir + "'");

    // ---- geometry from the resolved configuration
    const fs::path config = run_dir / "config.resolved.toml";
    SceneSpec spec;
    try {
        std::ifstream in(config);
        if (!in)
            return fail(ExitStatus::bad_input,
                        "cannot read '" + config.string() + "' (the run's resolved configuration)");
        std::stringstream text;
        text << in.rdbuf();
        spec = parse_scene(text.str(), config.string());
    } catch (const std::exception& err) {
        return fail(ExitStatus::bad_input, err.what());
    }
    if (!spec.fault_fold.enabled)
        return fail(ExitStatus::bad_input,
                    "'" + config.string() + "' has no [fault_fold] table: analyse needs a fault-fold run");
    const FaultFoldSpec& ff = spec.fault_fold;
    const bool hw_right = ff.hanging_wall_right;
    const RunGeometry geometry = run_geometry(ff);
    FaultTrace fault;
    fault.tip_x = geometry.canonical_tip_x_m;  // canonical frame: hanging wall on the right
    fault.dip_deg = ff.dip;

    HorizonOptions ho;
    MetricOptions mo;
    mo.threshold_deg = options.threshold_deg;
    mo.sensitivity_deg.clear();
    for (const double t : {2.0, 3.0, 5.0})
        if (std::fabs(t - options.threshold_deg) > 1e-9) mo.sensitivity_deg.push_back(t);
    mo.bond_band_surface_depth = 0.5 * spec.fault_fold.layer_thickness * spec.fault_fold.scale();  // half a layer

    const fs::path figures = run_dir / "figures";
    RunMetrics out;
    std::deque<Source> history;  // recent entries, for the incremental strain
    Source prev_snapshot;
    bool have_prev_snapshot = false;
    std::vector<std::string> written;
    std::size_t is = 0, ifr = 0;
    auto read = [&](const fs::path& p, bool snap) {
        Source s;
        s.path = p;
        s.snapshot = snap;
        const std::string stem = p.stem().string();
        s.index = std::atoi(stem.substr(stem.find('_') + 1).c_str());
        s.frame = read_snapshot(p.string());
        if (!hw_right) mirror_frame_x(s.frame, 0.5 * ff.width);
        return s;
    };
    try {
        std::optional<Source> next_snap, next_frame;
        while (true) {
            if (!next_snap && is < snaps.size()) next_snap = read(snaps[is++], true);
            if (!next_frame && ifr < frames.size()) next_frame = read(frames[ifr++], false);
            if (!next_snap && !next_frame) break;
            Source cur;
            if (next_snap && next_frame && std::fabs(next_snap->frame.slip - next_frame->frame.slip) < 1e-3) {
                next_frame.reset();  // the snapshot stands for the frame at the same slip
                continue;
            }
            if (next_snap && (!next_frame || next_snap->frame.slip <= next_frame->frame.slip)) {
                cur = std::move(*next_snap);
                next_snap.reset();
            } else {
                cur = std::move(*next_frame);
                next_frame.reset();
            }
            if (!(ho.bin_width > 0)) ho.bin_width = horizon_bin_width(cur.frame, ho);  // fixed from the first entry
            fault.slip = cur.frame.slip;
            const FrameMetrics fm = frame_metrics(cur.frame, fault, ho, mo);

            MetricsEntry e = metrics_entry(fm, cur.snapshot);
            e.file = relative_to(cur.path, run_dir);

            // fault tip from the incremental strain over the last ~50 m of slip
            const Source* base = nullptr;
            for (const Source& h : history) {
                const double ds = cur.frame.slip - h.frame.slip;
                if (ds >= 0.5 * strain_window - 1e-6 && ds <= 1.5 * strain_window + 1e-6 &&
                    (!base ||
                     std::fabs(ds - strain_window) < std::fabs(cur.frame.slip - base->frame.slip - strain_window)))
                    base = &h;
            }
            if (base) {
                const StrainField sf = particle_strain(base->frame, cur.frame, StrainOptions{});
                e.strain_tip = EntryStrainTip{strain_fault_tip(sf, fault), base->frame.slip};
            }

            // strain map between consecutive snapshots
            if (cur.snapshot && have_prev_snapshot) {
                const StrainField sf = particle_strain(prev_snapshot.frame, cur.frame, StrainOptions{});
                fs::create_directories(figures, ec);
                if (ec) return fail(ExitStatus::failed, "cannot create '" + figures.string() + "': " + ec.message());
                char name[64];
                std::snprintf(name, sizeof name, "strain_%04d.png", cur.index);
                StrainMapOptions so;
                char title[160];
                std::snprintf(title, sizeof title, "%s: strain, slip %.0f to %.0f m%s", spec.name.c_str(),
                              prev_snapshot.frame.slip, cur.frame.slip, hw_right ? "" : " (mirrored)");
                so.title = title;
                so.gamma_max = 1.0;
                so.dilatation_max = 0.2;
                const std::string png = (figures / name).string();
                if (!sf.id.empty()) {
                    try {
                        render_strain_map(sf.x, sf.y, sf.r, sf.gamma, sf.dilatation, png, so);
                    } catch (const std::exception& err) {
                        return fail(ExitStatus::failed, err.what());
                    }
                    written.push_back(png);
                    std::printf("%s\n", png.c_str());
                    std::fflush(stdout);
                }
                e.strain_map = relative_to(png, run_dir);
            }
            out.entries.push_back(std::move(e));

            if (cur.snapshot) {
                prev_snapshot = cur;
                have_prev_snapshot = true;
            }
            history.push_back(std::move(cur));
            while (history.size() > 4) history.pop_front();
        }
    } catch (const std::exception& err) {
        return fail(ExitStatus::bad_input, err.what());
    }

    out.run_dir = fs::absolute(run_dir).lexically_normal().string();
    out.scene = spec.name;
    out.options = analysis_settings(ho, mo, strain_window);
    BreachCriterion bc;
    bc.persist = options.breach_persist;
    bc.torn_depth_m = options.breach_torn_depth_m;
    bc.min_offset_m = options.breach_min_offset_m >= 0
                          ? options.breach_min_offset_m
                          : 0.5 * spec.fault_fold.layer_thickness * spec.fault_fold.scale();
    out.summary = summarise_run(out.entries, geometry, ho.bin_width, mo.threshold_deg, bc);
    const std::string path = (run_dir / metrics_file_name).string();
    try {
        write_metrics_file(path, out);
    } catch (const std::exception& err) {
        return fail(ExitStatus::failed, err.what());
    }
    std::printf("%s\n", path.c_str());
    return ExitStatus::done;
}

}  // namespace stratadem
