//! \file cover_faults_run.cpp  The cover faults of a run (cover_faults_run.hpp).
#include "repro/cover_faults_run.hpp"

#include "repro/json_number.hpp"
#include "repro/run_files.hpp"
#include "repro/run_summary.hpp"
#include "repro/track_file.hpp"

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

//! The keys of cover_faults.json's summaries, for its writer and its reader alike.
namespace key {
constexpr const char *format = "format", *snapshots = "snapshots", *slip = "slip_m", *from_slip = "from_slip_m",
                     *summary = "summary", *faults = "faults", *synthetic = "synthetic", *antithetic = "antithetic",
                     *reaching = "reaching_top", *syn_reaching = "synthetic_reaching_top",
                     *anti_reaching = "antithetic_reaching_top", *main_dip = "main_dip_deg",
                     *main_near = "main_near_surface_dip_deg", *main_depth = "main_top_depth_m",
                     *main_sense = "main_sense", *surface_dip = "surface_fault_dip_deg";
}  // namespace key

//! A length of the file, m, to 1 mm; an angle to 0.01 degree.
json length(double v)
{
    return json_number(std::round(v * 1e3) / 1e3);
}
json angle(double v)
{
    return json_number(std::round(v * 1e2) / 1e2);
}

//! The free elements of `f` of the strata whose faults are sought.
Frame strata_elements(const Frame& f, FaultStrata strata)
{
    Frame g;
    g.step = f.step, g.time = f.time, g.slip = f.slip, g.label = f.label, g.sea_level = f.sea_level;
    g.material_names = f.material_names;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        if ((f.package[i] == 0) != (strata == FaultStrata::pregrowth) || f.body[i] >= 0) continue;
        g.x.push_back(f.x[i]), g.y.push_back(f.y[i]), g.vx.push_back(f.vx[i]), g.vy.push_back(f.vy[i]);
        g.radius.push_back(f.radius[i]), g.material.push_back(f.material[i]), g.layer.push_back(f.layer[i]);
        g.package.push_back(f.package[i]), g.body.push_back(-1), g.id.push_back(f.id[i]);
    }
    return g;
}

CoverFaultsSummary summarise(double slip, double from_slip, const CoverFaults& cf, double top_reach)
{
    CoverFaultsSummary s;
    s.slip_m = slip;
    s.from_slip_m = from_slip;
    for (const CoverFaultTrace& t : cf.traces) {
        const bool syn = t.sense == FaultSense::synthetic, reaches = t.top_depth_m <= top_reach;
        ++s.faults;
        ++(syn ? s.synthetic : s.antithetic);
        if (reaches) ++s.reaching_top, ++(syn ? s.synthetic_reaching_top : s.antithetic_reaching_top);
        if (reaches && std::isnan(s.surface_fault_dip_deg)) s.surface_fault_dip_deg = t.near_surface_dip_deg;
    }
    if (!cf.traces.empty()) {
        const CoverFaultTrace& m = cf.traces.front();
        s.main_dip_deg = m.dip_deg;
        s.main_near_surface_dip_deg = m.near_surface_dip_deg;
        s.main_top_depth_m = m.top_depth_m;
        s.main_sense = fault_sense_name(m.sense);
    }
    return s;
}

json summary_json(const CoverFaultsSummary& s)
{
    auto count = [](double c) { return static_cast<int>(c); };
    return {{key::faults, count(s.faults)},
            {key::synthetic, count(s.synthetic)},
            {key::antithetic, count(s.antithetic)},
            {key::reaching, count(s.reaching_top)},
            {key::syn_reaching, count(s.synthetic_reaching_top)},
            {key::anti_reaching, count(s.antithetic_reaching_top)},
            {key::main_dip, angle(s.main_dip_deg)},
            {key::main_near, angle(s.main_near_surface_dip_deg)},
            {key::main_depth, length(s.main_top_depth_m)},
            {key::main_sense, s.main_sense.empty() ? json(nullptr) : json(s.main_sense)},
            {key::surface_dip, angle(s.surface_fault_dip_deg)}};
}

json trace_json(const CoverFaultTrace& t)
{
    json x = json::array(), y = json::array();
    for (std::size_t k = 0; k < t.x.size(); ++k) x.push_back(length(t.x[k])), y.push_back(length(t.y[k]));
    return {{"sense", fault_sense_name(t.sense)},
            {"dip_deg", angle(t.dip_deg)},
            {"near_surface_dip_deg", angle(t.near_surface_dip_deg)},
            {"x_top_m", length(t.x_top)},
            {"y_top_m", length(t.y_top)},
            {"y_bottom_m", length(t.y_bottom)},
            {"top_depth_m", length(t.top_depth_m)},
            {"strain_m", length(t.strain)},
            {"x_m", x},
            {"y_m", y}};
}

}  // namespace

const char* fault_strata_name(FaultStrata s)
{
    return s == FaultStrata::pregrowth ? "pregrowth" : "growth";
}

const char* faults_file_name(FaultStrata s)
{
    return s == FaultStrata::pregrowth ? cover_faults_file_name : growth_faults_file_name;
}

std::vector<CoverFaultsSummary> cover_faults_summaries_from_json(const json& j)
{
    std::vector<CoverFaultsSummary> out;
    for (const json& s : track_file_snapshots(j, cover_faults_format, "a cover-faults file")) {
        const auto sum = s.find(key::summary);
        if (!s.contains(key::slip) || !s[key::slip].is_number() || sum == s.end() || !sum->is_object())
            throw std::invalid_argument(std::string("cover-faults file: a snapshot without \"") + key::slip +
                                        "\" or \"" + key::summary + "\"");
        CoverFaultsSummary v;
        v.slip_m = s[key::slip].get<double>();
        v.from_slip_m = json_number_or_nan(s, key::from_slip);
        v.faults = sum->value(key::faults, 0.0);
        v.synthetic = sum->value(key::synthetic, 0.0);
        v.antithetic = sum->value(key::antithetic, 0.0);
        v.reaching_top = sum->value(key::reaching, 0.0);
        v.synthetic_reaching_top = sum->value(key::syn_reaching, 0.0);
        v.antithetic_reaching_top = sum->value(key::anti_reaching, 0.0);
        v.main_dip_deg = json_number_or_nan(*sum, key::main_dip);
        v.main_near_surface_dip_deg = json_number_or_nan(*sum, key::main_near);
        v.main_top_depth_m = json_number_or_nan(*sum, key::main_depth);
        v.surface_fault_dip_deg = json_number_or_nan(*sum, key::surface_dip);
        const auto ms = sum->find(key::main_sense);
        if (ms != sum->end() && ms->is_string()) v.main_sense = ms->get<std::string>();
        out.push_back(v);
    }
    return out;
}

std::vector<CoverFaultsSummary> read_cover_faults_file(const std::string& path)
{
    return read_track_file(path, cover_faults_summaries_from_json);
}

CoverFaultsRunResult cover_faults_run(const CoverFaultsRunRequest& r)
{
    if (!(r.window_m > 0) || !(r.top_reach_m >= 0))
        throw std::invalid_argument("cover faults: the strain window must be > 0 m of slip, the top reach >= 0 m");
    check_cover_fault_options(r.options);  // before any file is read
    const fs::path run_dir(r.run_dir);
    const RunFiles files = list_run_files(run_dir);
    const SceneSpec spec = read_run_scene(run_dir);
    const RunGeometry geometry = run_geometry(spec.fault_fold);

    CoverFaultsRunResult out;
    json snapshots = json::array();
    EntriesBySlip by_slip(files, spec.fault_fold);
    std::deque<RunEntry> history;  // recent entries, the strata's elements only: the strain's starts
    double slab = 0, bin = 0, run_width = 0;
    while (true) {
        std::optional<RunEntry> cur;
        try {
            cur = by_slip.next();
        } catch (const std::exception& e) {
            throw AnalysisInputError(e.what());
        }
        if (!cur) break;
        cur->frame = strata_elements(cur->frame, r.strata);
        const RunEntry* base = cur->snapshot ? entry_about_before(history, cur->frame.slip, r.window_m) : nullptr;
        if (base) {
            const StrainField sf = particle_strain(base->frame, cur->frame, StrainOptions{});
            const CoverFaults cf = cover_fault_traces(sf, r.options);
            slab = cf.slab_height, bin = cf.bin_width, run_width = cf.max_run_width;
            json traces = json::array();
            for (const CoverFaultTrace& t : cf.traces) traces.push_back(trace_json(t));
            snapshots.push_back(
                {{key::slip, cur->frame.slip},
                 {key::from_slip, base->frame.slip},
                 {"file", fs::relative(cur->path, run_dir).generic_string()},
                 {"threshold_gamma", json_number(cf.threshold)},
                 {"wide_runs", cf.wide_runs},
                 {key::summary, summary_json(summarise(cur->frame.slip, base->frame.slip, cf, r.top_reach_m))},
                 {"traces", traces}});
            ++out.measured;
        }
        ++out.entries;
        if (r.progress) r.progress(cur->frame.slip, out.entries);
        history.push_back(std::move(*cur));
        while (history.size() > 4) history.pop_front();
    }
    if (out.measured == 0) {
        char window[32];
        std::snprintf(window, sizeof window, "%g", r.window_m);
        throw AnalysisInputError("run directory '" + run_dir.string() + "' has no snapshot with a frame or snapshot " +
                                 "about " + window + " m of slip before it: no incremental strain");
    }

    const CoverFaultOptions& o = r.options;
    json doc;
    doc[key::format] = cover_faults_format;
    doc["run_dir"] = fs::absolute(run_dir).lexically_normal().string();
    doc["scene"] = spec.name;
    doc["strata"] = fault_strata_name(r.strata);
    doc["geometry"] = track_file_geometry(geometry);
    doc["options"] = {{"window_m", r.window_m},       {"slab_height_m", slab},
                      {"bin_width_m", bin},           {"max_run_width_m", run_width},
                      {"gamma_min", o.gamma_min},     {"median_factor", o.median_factor},
                      {"min_dip_deg", o.min_dip_deg}, {"max_gap_slabs", o.max_gap_slabs},
                      {"min_height_m", o.min_height}, {"near_surface_depth_m", o.near_surface_depth},
                      {"top_reach_m", r.top_reach_m}};
    doc[key::snapshots] = std::move(snapshots);

    out.path = write_track_file(r.run_dir, r.out_dir, faults_file_name(r.strata), doc);
    return out;
}

}  // namespace stratadem
