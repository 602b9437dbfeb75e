//! \file interface_slip_run.cpp  The interface slip of a run (interface_slip_run.hpp).
#include "repro/interface_slip_run.hpp"

#include "core/io/atomic_file.hpp"
#include "repro/run_files.hpp"
#include "repro/run_summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

//! NaN as null, as every stratadem JSON file writes it.
json number(double v)
{
    return std::isfinite(v) ? json(v) : json(nullptr);
}

json numbers(const std::vector<double>& v)
{
    json a = json::array();
    for (const double x : v) a.push_back(number(x));
    return a;
}

//! What interface_slip.json says of the cumulative slip `p`: its far fields and its slip zone at the larger
//! of the request's threshold and 3 x the far-field noise, within the request's window of the fault line.
json zone_json(const InterfaceSlipProfile& p, const InterfaceSlipRunRequest& r, const RunGeometry& g)
{
    const InterfaceSlipOptions& o = r.options;
    const InterfaceSlipFarField far = interface_slip_far_field(p.slip, o.bin_width, o.far_field);
    const double threshold = std::max(r.zone_threshold_m, 3.0 * far.noise);
    const double fault_x = g.canonical_tip_x_m - p.z_ref / std::tan(g.dip_deg * M_PI / 180.0);
    const InterfaceSlipZone z =
        interface_slip_zone(p.slip, o.bin_width, threshold, fault_x - r.zone_window_m, fault_x + r.zone_window_m);
    json j{{"lower_layer", p.lower_layer},
           {"upper_layer", p.upper_layer},
           {"z_ref_m", number(p.z_ref)},
           {"fault_x_m", number(fault_x)},
           {"footwall_far_slip_m", far.footwall_mean},
           {"hanging_wall_far_slip_m", far.hanging_wall_mean},
           {"noise_m", far.noise},
           {"threshold_m", threshold},
           {"max_abs_slip_m", z.max_abs},
           {"x_max_m", z.first < 0 ? json(nullptr) : json(z.x_max)}};
    j["zone"] = z.first < 0 ? json(nullptr)
                            : json{{"x0_m", z.x0}, {"x1_m", z.x1}, {"width_m", z.width()}, {"at_window_edge", z.at_window_edge}};
    return j;
}

}  // namespace

InterfaceSlipRunResult interface_slip_run(const InterfaceSlipRunRequest& r)
{
    if (!(r.zone_threshold_m >= 0) || !(r.zone_window_m > 0))
        throw std::invalid_argument("interface_slip: the zone threshold must be >= 0 m and its window > 0 m");
    const fs::path run_dir(r.run_dir);
    const RunFiles files = list_run_files(run_dir);
    const SceneSpec spec = read_run_scene(run_dir);
    const RunGeometry geometry = run_geometry(spec.fault_fold);
    const InterfaceSlipOptions& o = r.options;

    InterfaceSlipRunResult out;
    InterfaceSlipAccumulator acc;
    json entries = json::array(), snapshots = json::array();
    double fit_radius = 0.0;
    int bins = 0;
    EntriesBySlip by_slip(files, spec.fault_fold);
    std::optional<RunEntry> prev;
    while (true) {
        std::optional<RunEntry> cur;
        try {
            cur = by_slip.next();
        } catch (const std::exception& e) {
            throw AnalysisInputError(e.what());
        }
        if (!cur) break;
        if (prev) {
            const InterfaceSlipIncrement inc = interface_slip_increment(prev->frame, cur->frame, spec.fault_fold.width, o);
            fit_radius = inc.fit_radius;
            bins = inc.bins;
            acc.add(inc);
        }
        const std::string file = fs::relative(cur->path, run_dir).generic_string();
        json zones = json::array();
        for (const InterfaceSlipProfile& p : acc.profiles()) zones.push_back(zone_json(p, r, geometry));
        entries.push_back({{"slip_m", cur->frame.slip}, {"snapshot", cur->snapshot}, {"file", file}, {"interfaces", zones}});
        if (cur->snapshot) {
            json profiles = json::array();
            for (const InterfaceSlipProfile& p : acc.profiles()) {
                json j = zone_json(p, r, geometry);
                j["slip_m"] = numbers(p.slip);
                j["increments"] = p.increments;
                profiles.push_back(std::move(j));
            }
            snapshots.push_back({{"slip_m", cur->frame.slip}, {"file", file}, {"interfaces", profiles}});
            ++out.snapshots;
        }
        ++out.entries;
        if (r.progress) r.progress(cur->frame.slip, out.entries);
        prev = std::move(cur);
    }
    if (out.entries < 2)
        throw AnalysisInputError("run directory '" + run_dir.string() +
                                 "' has one frame or snapshot: interface slip needs two or more");
    out.interfaces = static_cast<int>(acc.profiles().size());

    json doc;
    doc["format"] = interface_slip_format;
    doc["run_dir"] = fs::absolute(run_dir).lexically_normal().string();
    doc["scene"] = spec.name;
    doc["geometry"] = {{"width_m", geometry.width_m},
                       {"height_m", geometry.height_m},
                       {"tip_x_m", geometry.canonical_tip_x_m},
                       {"dip_deg", geometry.dip_deg},
                       {"x_frame", geometry.x_frame}};
    doc["options"] = {{"bin_width_m", o.bin_width},     {"contact_tolerance", o.contact_tolerance},
                      {"fit_radius_m", fit_radius},     {"min_points", o.min_points},
                      {"far_field_m", o.far_field},     {"zone_threshold_m", r.zone_threshold_m},
                      {"zone_window_m", r.zone_window_m}};
    doc["bins"] = bins;
    doc["entries"] = std::move(entries);
    doc["snapshots"] = std::move(snapshots);

    const fs::path dir = r.out_dir.empty() ? run_dir : fs::path(r.out_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
    out.path = (dir / interface_slip_file_name).string();
    write_file_atomically(out.path, doc.dump(1) + "\n");
    return out;
}

}  // namespace stratadem
