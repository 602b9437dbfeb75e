//! \file run_analysis.cpp  The analysis of a fault-fold run directory (see run_analysis.hpp).
#include "repro/run_analysis.hpp"

#include "core/io/snapshot_io.hpp"
#include "core/render/strain_map.hpp"
#include "repro/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

constexpr double strain_window = 50.0;  //!< m of slip for the incremental-strain fault tip

//! `step()`, with any exception but an AnalysisOutputError rethrown as an AnalysisInputError of the same message.
template <class Step> auto as_input_error(Step&& step) -> decltype(step())
{
    try {
        return step();
    } catch (const AnalysisInputError&) {
        throw;
    } catch (const AnalysisOutputError&) {
        throw;
    } catch (const std::exception& err) {
        throw AnalysisInputError(err.what());
    }
}

//! Half the scene's layer thickness, m: the bond band's surface depth and the default least breach offset.
double half_layer_m(const SceneSpec& spec)
{
    return 0.5 * spec.fault_fold.layer_thickness * spec.fault_fold.scale();
}

//! The metric options: the threshold θ_t, as sensitivity thresholds those of 2, 3, 5° that are not θ_t.
MetricOptions metric_options(double threshold_deg, const SceneSpec& spec)
{
    MetricOptions mo;
    mo.threshold_deg = threshold_deg;
    mo.sensitivity_deg.clear();
    for (const double t : {2.0, 3.0, 5.0})
        if (std::fabs(t - threshold_deg) > 1e-9) mo.sensitivity_deg.push_back(t);
    mo.bond_band_surface_depth = half_layer_m(spec);
    return mo;
}

//! The breach criterion of the request; a negative least offset is half the layer thickness.
BreachCriterion breach_criterion(const RunAnalysisRequest& request, const SceneSpec& spec)
{
    BreachCriterion bc;
    bc.persist = request.breach_persist;
    bc.torn_depth_m = request.breach_torn_depth_m;
    bc.min_offset_m = request.breach_min_offset_m >= 0 ? request.breach_min_offset_m : half_layer_m(spec);
    return bc;
}

//! What every entry of the run is analysed with; the horizon bin width is fixed by the first entry.
struct RunAnalysis {
    fs::path run_dir;
    SceneSpec spec;
    RunGeometry geometry;
    FaultTrace fault;  //!< in the canonical frame (hanging wall on the right), at the slip of the entry
    HorizonOptions ho;
    MetricOptions mo;
};

//! The analysis of `run_dir` with the scene `spec` and the threshold θ_t.
RunAnalysis start_analysis(const fs::path& run_dir, SceneSpec spec, double threshold_deg)
{
    RunAnalysis a;
    a.run_dir = run_dir;
    a.geometry = run_geometry(spec.fault_fold);
    a.fault.tip_x = a.geometry.canonical_tip_x_m;  // canonical frame: hanging wall on the right
    a.fault.dip_deg = spec.fault_fold.dip;
    a.mo = metric_options(threshold_deg, spec);
    a.spec = std::move(spec);
    return a;
}

//! `p` relative to `root`, with '/' separators.
std::string relative_to(const fs::path& p, const fs::path& root)
{
    return fs::relative(p, root).generic_string();
}

//! The metrics of `cur` (its file relative to the run), with the fault tip from the incremental strain
//! since the entry of `history` about strain_window of slip before it, when there is one.
MetricsEntry entry_metrics(RunAnalysis& a, const RunEntry& cur, const std::deque<RunEntry>& history)
{
    if (!(a.ho.bin_width > 0)) a.ho.bin_width = horizon_bin_width(cur.frame, a.ho);  // fixed from the first entry
    a.fault.slip = cur.frame.slip;
    const FrameMetrics fm = frame_metrics(cur.frame, a.fault, a.ho, a.mo);
    MetricsEntry e = metrics_entry(fm, cur.snapshot);
    e.file = relative_to(cur.path, a.run_dir);
    if (const RunEntry* base = entry_about_before(history, cur.frame.slip, strain_window)) {
        const StrainField sf = particle_strain(base->frame, cur.frame, StrainOptions{});
        e.strain_tip = EntryStrainTip{strain_fault_tip(sf, a.fault), base->frame.slip};
    }
    return e;
}

//! The title and colour scales of the strain map from snapshot `from` to snapshot `to`.
StrainMapOptions strain_map_options(const SceneSpec& spec, const RunEntry& from, const RunEntry& to)
{
    StrainMapOptions so;
    char title[160];
    std::snprintf(title, sizeof title, "%s: strain, slip %.0f to %.0f m%s", spec.name.c_str(), from.frame.slip,
                  to.frame.slip, spec.fault_fold.hanging_wall_right ? "" : " (mirrored)");
    so.title = title;
    so.gamma_max = 1.0;
    so.dilatation_max = 0.2;
    return so;
}

//! Writes figures/strain_NNNN.png, the strain from snapshot `from` to snapshot `to` (nothing when the strain
//! field is empty), and returns its path relative to the run, which the entry names either way.
std::string write_strain_map(const RunAnalysis& a, const RunEntry& from, const RunEntry& to,
                             const FileWritten& on_written)
{
    const StrainField sf = particle_strain(from.frame, to.frame, StrainOptions{});
    const fs::path figures = a.run_dir / "figures";
    std::error_code ec;
    fs::create_directories(figures, ec);
    if (ec) throw AnalysisOutputError("cannot create '" + figures.string() + "': " + ec.message());
    char name[64];
    std::snprintf(name, sizeof name, "strain_%04d.png", to.index);
    const std::string png = (figures / name).string();
    if (!sf.id.empty()) {
        try {
            render_strain_map(sf.x, sf.y, sf.r, sf.gamma, sf.dilatation, png, strain_map_options(a.spec, from, to));
        } catch (const std::exception& err) {
            throw AnalysisOutputError(err.what());
        }
        on_written(png);
    }
    return relative_to(png, a.run_dir);
}

//! The metrics of every entry of the run in order of slip, with a strain map between consecutive snapshots.
std::vector<MetricsEntry> analyse_entries(RunAnalysis& a, const RunFiles& files, const FileWritten& on_written)
{
    std::vector<MetricsEntry> entries;
    EntriesBySlip by_slip(files, a.spec.fault_fold);
    std::deque<RunEntry> history;  // recent entries, for the incremental strain
    std::optional<RunEntry> prev_snapshot;
    while (std::optional<RunEntry> cur = by_slip.next()) {
        MetricsEntry e = entry_metrics(a, *cur, history);
        if (cur->snapshot && prev_snapshot) e.strain_map = write_strain_map(a, *prev_snapshot, *cur, on_written);
        entries.push_back(std::move(e));
        if (cur->snapshot) prev_snapshot = *cur;
        history.push_back(std::move(*cur));
        while (history.size() > 4) history.pop_front();
    }
    return entries;
}

}  // namespace

RunMetrics analyse_run(const RunAnalysisRequest& request, const FileWritten& on_written)
{
    const fs::path run_dir(request.run_dir);
    const RunFiles files = list_run_files(run_dir);
    RunAnalysis a =
        start_analysis(run_dir, as_input_error([&] { return read_run_scene(run_dir); }), request.threshold_deg);
    RunMetrics out;
    out.entries = as_input_error([&] { return analyse_entries(a, files, on_written); });
    out.run_dir = fs::absolute(run_dir).lexically_normal().string();
    out.scene = a.spec.name;
    out.options = analysis_settings(a.ho, a.mo, strain_window);
    out.summary =
        summarise_run(out.entries, a.geometry, a.ho.bin_width, a.mo.threshold_deg, breach_criterion(request, a.spec));
    return out;
}

}  // namespace stratadem
