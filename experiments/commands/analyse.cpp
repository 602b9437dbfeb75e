//! \file analyse.cpp  Metrics of a fault-fold run directory: metrics.json and strain maps.
#include "experiments/commands/analyse.hpp"

#include "core/atomic_file.hpp"
#include "core/scene_reader.hpp"
#include "core/snapshot_io.hpp"
#include "core/strain_map.hpp"
#include "repro/breach.hpp"
#include "repro/horizons.hpp"
#include "repro/metrics.hpp"

#include <nlohmann/json.hpp>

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
using nlohmann::json;

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;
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

//! NaN -> null (nlohmann writes non-finite numbers as null anyway; this keeps it explicit).
json num(double v)
{
    return std::isfinite(v) ? json(v) : json(nullptr);
}

json round_array(const std::vector<double>& v, double q)
{
    json a = json::array();
    for (const double x : v) a.push_back(std::isfinite(x) ? json(std::round(x / q) * q) : json(nullptr));
    return a;
}

//! {"3": width, "2": ..., "5": ...}: a width per dip threshold (deg), keyed by the threshold.
json widths_by_threshold(const std::vector<std::pair<double, double>>& widths)
{
    json w = json::object();
    for (const auto& [t, width] : widths) {
        char key[32];
        std::snprintf(key, sizeof key, "%g", t);
        w[key] = num(width);
    }
    return w;
}

json horizon_json(const Horizon& h, const HorizonMetrics& m, const LayerBonds& b, bool profile)
{
    json j;
    j["layer"] = h.layer;
    j["package"] = h.package;
    if (!h.merged.empty()) j["merged_layers"] = h.merged;
    j["z_ref_m"] = num(h.z_ref);
    j["regional_dip_deg"] = num(m.regional_dip_deg);
    j["limb_dip_max_deg"] = num(m.limb_dip_max_deg);
    j["limb_dip_p95_deg"] = num(m.limb_dip_p95_deg);
    j["limb_dip_mean_deg"] = num(m.limb_dip_mean_deg);
    j["limb_x_m"] = num(m.limb_x);
    j["width_m"] = m.width_m;
    j["widths_m"] = widths_by_threshold(m.widths);
    j["zone_m"] = m.monocline.empty() ? json(nullptr) : json::array({m.monocline.x0, m.monocline.x1});
    if (m.fit.ok) {
        const json wf = widths_by_threshold(m.fit.widths);
        j["tanh_fit"] = json{{"x_c_m", m.fit.x_c},
                             {"w_m", m.fit.w},
                             {"amplitude_m", m.fit.amplitude},
                             {"slope", m.fit.slope},
                             {"rms_m", m.fit.rms},
                             {"limb_dip_deg", num(m.fit.limb_dip_deg)},
                             {"width_m", num(m.fit.width_m)},
                             {"widths_m", wf},
                             {"significant", m.fit.significant}};
    } else {
        j["tanh_fit"] = nullptr;
    }
    j["offset"] = h.offset;
    j["jumped"] = h.jumped;
    j["disconnected"] = h.disconnected;
    j["ends_apart"] = h.ends_apart;
    j["components"] = h.components;
    j["bonds"] = b.bonds;
    j["broken_bonds"] = b.broken;
    j["broken_bonds_in_band"] = b.in_band;
    j["bonded_blocks"] = b.blocks;
    j["jump_m"] = h.jump;
    j["split_x_m"] = num(h.split_x);
    j["throw_m"] = num(m.throw_m);
    j["z_fault_fw_m"] = num(h.z_fault_fw);
    j["z_fault_hw_m"] = num(h.z_fault_hw);
    j["hw_fault_dip_deg"] = num(m.hw_fault_dip_deg);
    j["syncline_width_m"] = num(m.syncline_width_m);
    j["anticline_width_m"] = num(m.anticline_width_m);
    if (profile && !h.x.empty()) {
        json p;
        p["x0_m"] = h.x.front();
        p["dx_m"] = h.bin_width;
        p["split"] = h.split;
        p["z_m"] = round_array(h.z, 0.01);
        p["z_raw_m"] = round_array(h.z_raw, 0.01);
        p["dip_deg"] = round_array(m.dip_deg, 0.01);
        j["profile"] = p;
    }
    return j;
}

json growth_json(const GrowthMetrics& g)
{
    return json{{"package", g.package},
                {"fault_x_m", num(g.fault_x)},
                {"fault_from_pregrowth", g.fault_from_pregrowth},
                {"t_ff_m", num(g.t_ff)},
                {"t_min_m", num(g.t_min)},
                {"t_max_m", num(g.t_max)},
                {"t_min_ratio", num(g.t_min_ratio)},
                {"t_max_ratio", num(g.t_max_ratio)},
                {"t_hw_m", num(g.t_hw)},
                {"t_fw_m", num(g.t_fw)},
                {"expansion_index", num(g.expansion_index)}};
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

//! The entry nearest in slip to `target` among those with a snapshot (any entry if none is within 30 m).
const json* nearest_entry(const json& entries, double target)
{
    const json* best = nullptr;
    double bd = 1e300;
    for (int pass = 0; pass < 2 && !best; ++pass)
        for (const json& e : entries) {
            if (pass == 0 && !e["snapshot"].get<bool>()) continue;
            const double d = std::fabs(e["slip_m"].get<double>() - target);
            if (d < bd && (pass == 1 || d <= 30.0)) bd = d, best = &e;
        }
    return best;
}

json dip_profile_at(const json& entries, double target)
{
    const json* e = nearest_entry(entries, target);
    if (!e) return nullptr;
    json out;
    out["slip_m"] = (*e)["slip_m"];
    json hs = json::array();
    double best_p95 = -1, best_max = -1;
    int best_layer = -1;
    for (const json& h : (*e)["horizons"]) {
        if (h["package"].get<int>() != 0) continue;
        hs.push_back(json{{"layer", h["layer"]},
                          {"z_ref_m", h["z_ref_m"]},
                          {"limb_dip_p95_deg", h["limb_dip_p95_deg"]},
                          {"limb_dip_max_deg", h["limb_dip_max_deg"]},
                          {"limb_dip_mean_deg", h["limb_dip_mean_deg"]},
                          {"width_m", h["width_m"]},
                          {"widths_m", h["widths_m"]},
                          {"tanh_fit", h["tanh_fit"]},
                          {"offset", h["offset"]}});
        if (h["limb_dip_p95_deg"].is_number() && h["limb_dip_p95_deg"].get<double>() > best_p95)
            best_p95 = h["limb_dip_p95_deg"].get<double>(), best_layer = h["layer"].get<int>();
        if (h["limb_dip_max_deg"].is_number()) best_max = std::max(best_max, h["limb_dip_max_deg"].get<double>());
    }
    out["pregrowth"] = hs;
    out["max_limb_dip_p95_deg"] = best_p95 >= 0 ? json(best_p95) : json(nullptr);
    out["max_limb_dip_p95_layer"] = best_layer;
    out["max_limb_dip_max_deg"] = best_max >= 0 ? json(best_max) : json(nullptr);
    out["widening"] = (*e)["widening"];
    out["widening_fit"] = (*e)["widening_fit"];
    out["top_pregrowth_offset"] = (*e)["top_pregrowth_offset"];
    return out;
}

//! The top pregrowth horizon of every entry, for the breach criterion (repro/breach.hpp); torn_through
//! from the pregrowth horizons within torn_depth_m below it (by regional height z_ref).
std::vector<BreachSample> breach_samples(const json& entries, double torn_depth_m)
{
    std::vector<BreachSample> out;
    for (const json& e : entries) {
        BreachSample b;
        b.slip_m = e["slip_m"].get<double>();
        b.snapshot = e["snapshot"].get<bool>();
        double z_top = 0;
        for (const json& h : e["horizons"])
            if (h["layer"] == e["top_pregrowth_layer"]) {
                b.offset = h["offset"].get<bool>();
                b.disconnected = h["disconnected"].get<bool>();
                b.ends_apart = h["ends_apart"].get<bool>();
                b.jump_m = h["jump_m"].is_number() ? h["jump_m"].get<double>() : 0.0;
                z_top = h["z_ref_m"].is_number() ? h["z_ref_m"].get<double>() : 0.0;
            }
        b.torn_through = b.ends_apart;
        for (const json& h : e["horizons"])
            if (h["package"].get<int>() == 0 && h["z_ref_m"].is_number() &&
                h["z_ref_m"].get<double>() > z_top - torn_depth_m && !h["ends_apart"].get<bool>())
                b.torn_through = false;
        out.push_back(b);
    }
    return out;
}

json make_summary(json& entries, const json& geometry, double bin_width, double threshold, const BreachCriterion& bc)
{
    json s;
    s["geometry"] = geometry;
    s["bin_width_m"] = bin_width;
    s["threshold_deg"] = threshold;
    const BreachResult br = find_breach(breach_samples(entries, bc.torn_depth_m), bc);
    for (std::size_t k = 0; k < entries.size(); ++k) {
        entries[k]["top_pregrowth_breach_evidence"] = static_cast<bool>(br.evidence[k]);
        entries[k]["breached"] = br.index >= 0 && static_cast<int>(k) >= br.index;
    }
    const json breach = num(br.slip_m);
    s["breach_slip_m"] = breach;
    s["breach_slip_snapshots_m"] = num(br.slip_snapshots_m);
    s["breach_criterion"] = json{{"min_offset_m", bc.min_offset_m},
                                 {"persist_entries", bc.persist},
                                 {"first_offset_slip_m", num(br.first_offset_m)},
                                 {"split_slip_m", num(br.split_slip_m)},
                                 {"torn_depth_m", bc.torn_depth_m},
                                 {"untorn_step_slip_m", num(br.untorn_step_slip_m)},
                                 {"torn_top_slip_m", num(br.torn_top_slip_m)}};
    // the cross-check: the broken-bond band reaches the top pregrowth horizon, persisting like the breach
    std::vector<bool> band_at_top;
    bool band_available = false;
    for (const json& e : entries) {
        band_available = band_available || e["bond_band"]["available"].get<bool>();
        band_at_top.push_back(e["bond_band"]["at_top"].get<bool>());
    }
    const int band_breach = first_persistent(band_at_top, bc.persist);
    s["bond_band_available"] = band_available;
    s["bond_band_breach_slip_m"] = band_breach >= 0 ? entries[band_breach]["slip_m"] : json(nullptr);
    // the first entry (normally slip 0, before faulting): what noise alone gives
    if (!entries.empty()) {
        const json& first = entries.front();
        std::vector<double> p95, width;
        for (const json& h : first["horizons"])
            if (h["package"].get<int>() == 0) {
                if (h["limb_dip_p95_deg"].is_number()) p95.push_back(h["limb_dip_p95_deg"].get<double>());
                width.push_back(h["width_m"].get<double>());
            }
        s["noise_floor"] = json{
            {"slip_m", first["slip_m"]},
            {"median_limb_dip_p95_deg", num(median_of(p95))},
            {"max_limb_dip_p95_deg", p95.empty() ? json(nullptr) : json(*std::max_element(p95.begin(), p95.end()))},
            {"median_width_m", num(median_of(width))}};
        // how many bonded blocks the top pregrowth horizon starts in (1: one piece; docs/metrics.md)
        s["top_pregrowth_bonded_blocks_at_start"] = nullptr;
        for (const json& h : first["horizons"])
            if (h["layer"] == first["top_pregrowth_layer"] && h["package"].get<int>() == 0 && h["bonds"].get<int>() > 0)
                s["top_pregrowth_bonded_blocks_at_start"] = h["bonded_blocks"];
    }
    s["at_250m"] = dip_profile_at(entries, 250.0);
    s["at_750m"] = dip_profile_at(entries, 750.0);

    // tip height vs slip, and its slope before breaching (propagation-to-slip ratio P/S)
    json tip = json::array(), stip = json::array(), btip = json::array();
    std::vector<double> xs, ys;
    for (const json& e : entries) {
        const double slip = e["slip_m"].get<double>();
        tip.push_back(json::array({slip, e["tip_height_m"]}));
        if (e["bond_band"]["y_m"].is_number()) btip.push_back(json::array({slip, e["bond_band"]["y_m"]}));
        if (e.contains("strain_tip") && e["strain_tip"]["found"].get<bool>())
            stip.push_back(json::array({slip, e["strain_tip"]["y_m"]}));
        if (breach.is_null() || slip < breach.get<double>())
            xs.push_back(slip), ys.push_back(e["tip_height_envelope_m"].get<double>());
    }
    s["tip_height_vs_slip"] = tip;
    s["strain_tip_height_vs_slip"] = stip;
    s["bond_band_height_vs_slip"] = btip;
    const LineFit ps = fit_line(xs, ys);
    s["propagation_to_slip"] = num(ps.slope);  // slope of the tip-height envelope vs slip before breaching

    // HW syncline / FW anticline after breaching; the final state
    double syn = -1, anti = -1;
    for (const json& e : entries) {
        if (breach.is_null() || e["slip_m"].get<double>() < breach.get<double>()) continue;
        if (e["max_syncline_width_m"].is_number()) syn = std::max(syn, e["max_syncline_width_m"].get<double>());
        if (e["max_anticline_width_m"].is_number()) anti = std::max(anti, e["max_anticline_width_m"].get<double>());
    }
    s["max_syncline_width_after_breach_m"] = syn >= 0 ? json(syn) : json(nullptr);
    s["max_anticline_width_after_breach_m"] = anti >= 0 ? json(anti) : json(nullptr);
    if (!entries.empty()) {
        const json& last = entries.back();
        json f;
        f["slip_m"] = last["slip_m"];
        f["max_syncline_width_m"] = last["max_syncline_width_m"];
        f["max_anticline_width_m"] = last["max_anticline_width_m"];
        f["growth"] = last["growth"];
        f["widening"] = last["widening"];
        f["widening_fit"] = last["widening_fit"];
        s["final"] = f;
    }
    // growth ratios at each snapshot
    json g = json::array();
    for (const json& e : entries)
        if (e["snapshot"].get<bool>() && !e["growth"].empty())
            g.push_back(json{{"slip_m", e["slip_m"]}, {"growth", e["growth"]}});
    s["growth_at_snapshots"] = g;
    return s;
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
    const double tip_actual = ff.tip_x < 0 ? 0.5 * ff.width : ff.tip_x;
    FaultTrace fault;
    fault.tip_x = hw_right ? tip_actual : ff.width - tip_actual;  // canonical frame: hanging wall on the right
    fault.dip_deg = ff.dip;
    json geometry{{"width_m", ff.width},
                  {"height_m", ff.height},
                  {"tip_x_m", tip_actual},
                  {"dip_deg", ff.dip},
                  {"hanging_wall", hw_right ? "right" : "left"},
                  {"canonical_tip_x_m", fault.tip_x},
                  {"x_frame", hw_right ? "as in the run" : "mirrored: x' = width - x (hanging wall on the right)"}};

    HorizonOptions ho;
    MetricOptions mo;
    mo.threshold_deg = options.threshold_deg;
    mo.sensitivity_deg.clear();
    for (const double t : {2.0, 3.0, 5.0})
        if (std::fabs(t - options.threshold_deg) > 1e-9) mo.sensitivity_deg.push_back(t);
    mo.bond_band_surface_depth = 0.5 * spec.fault_fold.layer_thickness * spec.fault_fold.scale();  // half a layer

    const fs::path figures = run_dir / "figures";
    json entries = json::array();
    std::deque<Source> history;  // recent entries, for the incremental strain
    Source prev_snapshot;
    bool have_prev_snapshot = false;
    std::vector<std::string> written;
    std::size_t is = 0, ifr = 0;
    double tip_envelope = 0.0;  // running maximum of the tip height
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

            json e;
            e["slip_m"] = cur.frame.slip;
            e["file"] = relative_to(cur.path, run_dir);
            e["snapshot"] = cur.snapshot;
            e["top_pregrowth_layer"] = fm.top_pregrowth >= 0 ? fm.horizons[fm.top_pregrowth].layer : -1;
            e["top_pregrowth_offset"] = fm.top_pregrowth_offset;
            e["tip_height_m"] = fm.tip_height;
            e["tip_layer"] = fm.tip_layer;
            tip_envelope = std::max(tip_envelope, fm.tip_height);
            e["tip_height_envelope_m"] = tip_envelope;
            e["highest_offset_height_m"] = fm.highest_offset_height;
            e["highest_offset_layer"] = fm.highest_offset_layer;
            e["highest_offset_growth_layer"] = fm.highest_offset_growth_layer;
            e["widening"] = json{{"n", fm.widening.n},
                                 {"slope", num(fm.widening.slope)},
                                 {"intercept_m", num(fm.widening.intercept)},
                                 {"r", num(fm.widening.r)},
                                 {"widens_upward", fm.widening.widens_upward}};
            e["widening_fit"] = json{{"n", fm.widening_fit.n},
                                     {"slope", num(fm.widening_fit.slope)},
                                     {"intercept_m", num(fm.widening_fit.intercept)},
                                     {"r", num(fm.widening_fit.r)},
                                     {"widens_upward", fm.widening_fit.widens_upward}};
            e["max_syncline_width_m"] = num(fm.max_syncline_width_m);
            e["max_anticline_width_m"] = num(fm.max_anticline_width_m);
            e["bond_band"] = json{{"available", fm.bond_band.available}, {"broken", fm.bond_band.broken},
                                  {"band_size", fm.bond_band.band_size}, {"x_m", num(fm.bond_band.x)},
                                  {"y_m", num(fm.bond_band.y)},          {"top_depth_m", num(fm.bond_band.top_depth)},
                                  {"at_top", fm.bond_band.at_top}};
            json hs = json::array();
            for (std::size_t k = 0; k < fm.horizons.size(); ++k)
                hs.push_back(horizon_json(fm.horizons[k], fm.metrics[k], fm.bonds[k], cur.snapshot));
            e["horizons"] = hs;
            json gs = json::array();
            for (const GrowthMetrics& g : fm.growth) gs.push_back(growth_json(g));
            e["growth"] = gs;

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
                const StrainTip tip = strain_fault_tip(sf, fault);
                e["strain_tip"] = json{{"found", tip.found},         {"x_m", num(tip.x)},
                                       {"y_m", num(tip.y)},          {"threshold", num(tip.threshold)},
                                       {"band_size", tip.band_size}, {"from_slip_m", base->frame.slip}};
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
                e["strain_map"] = relative_to(png, run_dir);
            }
            entries.push_back(std::move(e));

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

    json out;
    out["format"] = "stratadem-metrics-1";
    out["run_dir"] = fs::absolute(run_dir).lexically_normal().string();
    out["scene"] = spec.name;
    out["options"] = json{{"threshold_deg", mo.threshold_deg},
                          {"sensitivity_deg", mo.sensitivity_deg},
                          {"bin_width_m", ho.bin_width},
                          {"smooth_bins", ho.smooth_bins},
                          {"min_elements", ho.min_elements},
                          {"offset_threshold_m", 2.0 * ho.bin_width},
                          {"dip_half_bins", mo.dip_half_bins},
                          {"dip_baseline_m", 2.0 * mo.dip_half_bins * ho.bin_width},
                          {"far_field_m", mo.far_field},
                          {"growth_far_field_m", mo.growth_far_field},
                          {"growth_window_m", mo.growth_window},
                          {"growth_fault_reach_m", mo.growth_fault_reach},
                          {"fault_dip_reach_m", mo.fault_dip_reach},
                          {"strain_window_m", strain_window},
                          {"bond_band_surface_depth_m", mo.bond_band_surface_depth}};
    BreachCriterion bc;
    bc.persist = options.breach_persist;
    bc.torn_depth_m = options.breach_torn_depth_m;
    bc.min_offset_m = options.breach_min_offset_m >= 0
                          ? options.breach_min_offset_m
                          : 0.5 * spec.fault_fold.layer_thickness * spec.fault_fold.scale();
    out["summary"] = make_summary(entries, geometry, ho.bin_width, mo.threshold_deg, bc);
    out["entries"] = entries;
    const std::string path = (run_dir / "metrics.json").string();
    try {
        write_file_atomically(path, out.dump(1) + "\n");
    } catch (const std::exception& err) {
        return fail(ExitStatus::failed, err.what());
    }
    std::printf("%s\n", path.c_str());
    return ExitStatus::done;
}

}  // namespace stratadem
