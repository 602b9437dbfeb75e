//! \file interface_slip_run.cpp  The interface slip of a run (interface_slip_run.hpp).
#include "repro/interface_slip_run.hpp"

#include "repro/json_number.hpp"
#include "repro/metrics.hpp"
#include "repro/run_files.hpp"
#include "repro/run_summary.hpp"
#include "repro/track_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

//! The keys of interface_slip.json's summaries, for its writer and its reader alike.
namespace key {
constexpr const char *format = "format", *snapshots = "snapshots", *slip = "slip_m", *summary = "summary",
                     *interfaces = "interfaces", *up_dip = "up_dip_slip_median_m", *down_dip = "down_dip_slip_median_m",
                     *zone_width = "zone_width_median_m", *widening = "zone_widening",
                     *up_zone_width = "up_dip_zone_width_median_m", *up_widening = "up_dip_zone_widening",
                     *footwall_slide = "footwall_slide_m";
}  // namespace key

//! A length of the file, m, to 0.1 mm (far below any slip it resolves; keeps the file small).
json length(double v)
{
    return json_number(std::round(v * 1e4) / 1e4);
}

json lengths(const std::vector<double>& v)
{
    json a = json::array();
    for (const double x : v) a.push_back(length(x));
    return a;
}

//! One interface's cumulative slip as read: its far fields, threshold and zone within the window of its fault line.
struct InterfaceReading {
    const InterfaceSlipProfile* profile = nullptr;
    double fault_x = 0.0, threshold = 0.0;
    InterfaceSlipFarField far;
    InterfaceSlipZone zone, up_dip, down_dip;  //!< of either sense, of each
};

//! The reading of `p` after `slip` m of fault slip, at the largest of the request's threshold, its fraction of
//! the fault slip and 3 x the profile's far-field noise.
InterfaceReading read_interface(const InterfaceSlipProfile& p, double slip, const InterfaceSlipRunRequest& r,
                                const RunGeometry& g)
{
    InterfaceReading i;
    i.profile = &p;
    const InterfaceSlipOptions& o = r.options;
    i.far = interface_slip_far_field(p.slip, o.bin_width, o.far_field);
    i.threshold = std::max({r.zone_threshold_m, r.zone_slip_fraction * slip, 3.0 * i.far.noise});
    FaultTrace fault;  // the basement fault's up-dip line in the canonical frame
    fault.tip_x = g.canonical_tip_x_m;
    fault.dip_deg = g.dip_deg;
    i.fault_x = fault.x_at(p.z_ref);
    const double x_lo = i.fault_x - r.zone_window_m, x_hi = i.fault_x + r.zone_window_m;
    i.zone = interface_slip_zone(p.slip, o.bin_width, i.threshold, x_lo, x_hi);
    i.up_dip = interface_slip_zone(p.slip, o.bin_width, i.threshold, x_lo, x_hi, SlipSense::up_dip);
    i.down_dip = interface_slip_zone(p.slip, o.bin_width, i.threshold, x_lo, x_hi, SlipSense::down_dip);
    return i;
}

json zone_json(const InterfaceSlipZone& z)
{
    return z.first < 0
               ? json(nullptr)
               : json{{"x0_m", z.x0}, {"x1_m", z.x1}, {"width_m", z.width()}, {"at_window_edge", z.at_window_edge}};
}

json reading_json(const InterfaceReading& i)
{
    const InterfaceSlipProfile& p = *i.profile;
    const InterfaceSlipZone& z = i.zone;
    json j{{"lower_layer", p.lower_layer},
           {"upper_layer", p.upper_layer},
           {"z_ref_m", length(p.z_ref)},
           {"fault_x_m", length(i.fault_x)},
           {"footwall_far_slip_m", length(i.far.footwall_mean)},
           {"hanging_wall_far_slip_m", length(i.far.hanging_wall_mean)},
           {"noise_m", length(i.far.noise)},
           {"threshold_m", length(i.threshold)},
           {"max_abs_slip_m", length(z.max_abs)},
           {"up_dip_slip_m", length(-z.most_negative)},
           {"down_dip_slip_m", length(z.most_positive)},
           {"x_max_m", z.first < 0 ? json(nullptr) : json(z.x_max)}};
    j["zone"] = zone_json(z);
    j["up_dip_zone"] = zone_json(i.up_dip);
    j["down_dip_zone"] = zone_json(i.down_dip);
    return j;
}

InterfaceSlipSummary summarise(double slip, const std::vector<InterfaceReading>& readings)
{
    InterfaceSlipSummary s;
    s.slip_m = slip;
    s.interfaces = static_cast<int>(readings.size());
    if (readings.empty()) return s;
    std::vector<double> up, down, width, zone_z, zone_w, up_width, up_z, up_w;
    s.footwall_slide_m = 0.0;
    for (const InterfaceReading& i : readings) {
        up.push_back(-i.zone.most_negative);
        down.push_back(i.zone.most_positive);
        width.push_back(i.zone.width());
        up_width.push_back(i.up_dip.width());
        if (i.zone.first >= 0) zone_z.push_back(i.profile->z_ref), zone_w.push_back(i.zone.width());
        if (i.up_dip.first >= 0) up_z.push_back(i.profile->z_ref), up_w.push_back(i.up_dip.width());
        s.footwall_slide_m = std::max(s.footwall_slide_m, std::fabs(i.far.footwall_mean));
    }
    s.up_dip_m = median_of(up);
    s.down_dip_m = median_of(down);
    s.zone_width_m = median_of(width);
    s.zone_widening = fit_line(zone_z, zone_w).slope;
    s.up_dip_zone_width_m = median_of(up_width);
    s.up_dip_zone_widening = fit_line(up_z, up_w).slope;
    return s;
}

json summary_json(const InterfaceSlipSummary& s)
{
    return {{key::interfaces, s.interfaces},
            {key::up_dip, length(s.up_dip_m)},
            {key::down_dip, length(s.down_dip_m)},
            {key::zone_width, length(s.zone_width_m)},
            {key::widening, json_number(s.zone_widening)},
            {key::up_zone_width, length(s.up_dip_zone_width_m)},
            {key::up_widening, json_number(s.up_dip_zone_widening)},
            {key::footwall_slide, length(s.footwall_slide_m)}};
}

}  // namespace

std::vector<InterfaceSlipSummary> interface_slip_summaries_from_json(const json& j)
{
    std::vector<InterfaceSlipSummary> out;
    for (const json& s : track_file_snapshots(j, interface_slip_format, "an interface-slip file")) {
        const auto sum = s.find(key::summary);
        if (!s.contains(key::slip) || !s[key::slip].is_number() || sum == s.end() || !sum->is_object())
            throw std::invalid_argument(std::string("interface-slip file: a snapshot without \"") + key::slip +
                                        "\" or \"" + key::summary + "\"");
        InterfaceSlipSummary v;
        v.slip_m = s[key::slip].get<double>();
        v.interfaces = sum->value(key::interfaces, 0);
        v.up_dip_m = json_number_or_nan(*sum, key::up_dip);
        v.down_dip_m = json_number_or_nan(*sum, key::down_dip);
        v.zone_width_m = json_number_or_nan(*sum, key::zone_width);
        v.zone_widening = json_number_or_nan(*sum, key::widening);
        v.up_dip_zone_width_m = json_number_or_nan(*sum, key::up_zone_width);
        v.up_dip_zone_widening = json_number_or_nan(*sum, key::up_widening);
        v.footwall_slide_m = json_number_or_nan(*sum, key::footwall_slide);
        out.push_back(v);
    }
    return out;
}

std::vector<InterfaceSlipSummary> read_interface_slip_file(const std::string& path)
{
    return read_track_file(path, interface_slip_summaries_from_json);
}

InterfaceSlipRunResult interface_slip_run(const InterfaceSlipRunRequest& r)
{
    if (!(r.zone_threshold_m >= 0) || !(r.zone_slip_fraction >= 0) || !(r.zone_window_m > 0))
        throw std::invalid_argument("interface_slip: the zone threshold and its fraction of the fault slip must be "
                                    ">= 0, its window > 0 m");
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
            const InterfaceSlipIncrement inc =
                interface_slip_increment(prev->frame, cur->frame, spec.fault_fold.width, o);
            fit_radius = inc.fit_radius;
            bins = inc.bins;
            acc.add(inc);
        }
        std::vector<InterfaceReading> readings;
        for (const InterfaceSlipProfile& p : acc.profiles())
            readings.push_back(read_interface(p, cur->frame.slip, r, geometry));
        const std::string file = fs::relative(cur->path, run_dir).generic_string();
        json zones = json::array();
        for (const InterfaceReading& i : readings) zones.push_back(reading_json(i));
        entries.push_back(
            {{key::slip, cur->frame.slip}, {"snapshot", cur->snapshot}, {"file", file}, {key::interfaces, zones}});
        if (cur->snapshot) {
            json profiles = json::array();
            for (const InterfaceReading& i : readings) {
                json j = reading_json(i);
                j["slip_m"] = lengths(i.profile->slip);
                j["increments"] = i.profile->increments;
                profiles.push_back(std::move(j));
            }
            snapshots.push_back({{key::slip, cur->frame.slip},
                                 {"file", file},
                                 {key::summary, summary_json(summarise(cur->frame.slip, readings))},
                                 {key::interfaces, profiles}});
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
    doc[key::format] = interface_slip_format;
    doc["run_dir"] = fs::absolute(run_dir).lexically_normal().string();
    doc["scene"] = spec.name;
    doc["geometry"] = track_file_geometry(geometry);
    doc["options"] = {{"bin_width_m", o.bin_width},
                      {"contact_tolerance", o.contact_tolerance},
                      {"fit_radius_m", fit_radius},
                      {"min_points", o.min_points},
                      {"far_field_m", o.far_field},
                      {"zone_threshold_m", r.zone_threshold_m},
                      {"zone_slip_fraction", r.zone_slip_fraction},
                      {"zone_window_m", r.zone_window_m}};
    doc["bins"] = bins;
    doc["entries"] = std::move(entries);
    doc[key::snapshots] = std::move(snapshots);

    out.path = write_track_file(r.run_dir, r.out_dir, interface_slip_file_name, doc);
    return out;
}

}  // namespace stratadem
