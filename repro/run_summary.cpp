//! \file run_summary.cpp  Entries and the summary of a run's metrics (see run_summary.hpp).
#include "repro/run_summary.hpp"

#include "core/spec/scene_spec.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <limits>

namespace stratadem {
namespace {

std::vector<double> rounded(const std::vector<double>& v, double q)
{
    std::vector<double> out;
    for (const double x : v) out.push_back(std::isfinite(x) ? std::round(x / q) * q : metrics_nan);
    return out;
}

HorizonRecord horizon_record(const Horizon& h, const HorizonMetrics& m, const LayerBonds& b, bool profile)
{
    HorizonRecord r;
    r.layer = h.layer;
    r.package = h.package;
    r.merged_layers = h.merged;
    r.z_ref_m = h.z_ref;
    r.regional_dip_deg = m.regional_dip_deg;
    r.limb_dip_max_deg = m.limb_dip_max_deg;
    r.limb_dip_p95_deg = m.limb_dip_p95_deg;
    r.limb_dip_mean_deg = m.limb_dip_mean_deg;
    r.limb_x_m = m.limb_x;
    r.width_m = m.width_m;
    r.widths_m = m.widths;
    if (!m.monocline.empty()) r.zone_m = {m.monocline.x0, m.monocline.x1};
    if (m.fit.ok) r.tanh_fit = m.fit;
    r.offset = h.offset;
    r.jumped = h.jumped;
    r.disconnected = h.disconnected;
    r.ends_apart = h.ends_apart;
    r.components = h.components;
    r.bonds = b;
    r.jump_m = h.jump;
    r.split_x_m = h.split_x;
    r.throw_m = m.throw_m;
    r.z_fault_fw_m = h.z_fault_fw;
    r.z_fault_hw_m = h.z_fault_hw;
    r.hw_fault_dip_deg = m.hw_fault_dip_deg;
    r.syncline_width_m = m.syncline_width_m;
    r.anticline_width_m = m.anticline_width_m;
    if (profile && !h.x.empty())
        r.profile = HorizonProfile{
            h.x.front(), h.bin_width, h.split, rounded(h.z, 0.01), rounded(h.z_raw, 0.01), rounded(m.dip_deg, 0.01)};
    return r;
}

//! The entry nearest in slip to `target` among those with a snapshot (any entry if none is within 30 m); -1: none.
int nearest_entry(const std::vector<MetricsEntry>& entries, double target)
{
    int best = -1;
    double bd = 1e300;
    for (int pass = 0; pass < 2 && best < 0; ++pass)
        for (std::size_t k = 0; k < entries.size(); ++k) {
            if (pass == 0 && !entries[k].snapshot) continue;
            const double d = std::fabs(entries[k].slip_m - target);
            if (d < bd && (pass == 1 || d <= 30.0)) bd = d, best = static_cast<int>(k);
        }
    return best;
}

std::optional<DipProfileAt> dip_profile_at(const std::vector<MetricsEntry>& entries, double target)
{
    const int k = nearest_entry(entries, target);
    if (k < 0) return std::nullopt;
    const MetricsEntry& e = entries[static_cast<std::size_t>(k)];
    DipProfileAt out;
    out.slip_m = e.slip_m;
    double best_max = -1;
    for (const HorizonRecord& h : e.horizons) {
        if (h.package != 0) continue;
        out.pregrowth.push_back(h);
        if (std::isfinite(h.limb_dip_max_deg)) best_max = std::max(best_max, h.limb_dip_max_deg);
    }
    if (const HorizonRecord* steepest = steepest_pregrowth(e)) {
        out.max_limb_dip_p95_deg = steepest->limb_dip_p95_deg;
        out.max_limb_dip_p95_layer = steepest->layer;
    }
    out.max_limb_dip_max_deg = best_max >= 0 ? best_max : metrics_nan;
    out.widening = e.widening;
    out.widening_fit = e.widening_fit;
    out.top_pregrowth_offset = e.top_pregrowth_offset;
    return out;
}

//! The top pregrowth horizon of every entry, for the breach criterion (repro/breach.hpp); torn_through
//! from the pregrowth horizons within torn_depth_m below it (by regional height z_ref).
std::vector<BreachSample> breach_samples(const std::vector<MetricsEntry>& entries, double torn_depth_m)
{
    std::vector<BreachSample> out;
    for (const MetricsEntry& e : entries) {
        BreachSample b;
        b.slip_m = e.slip_m;
        b.snapshot = e.snapshot;
        double z_top = 0;
        for (const HorizonRecord& h : e.horizons)
            if (h.layer == e.top_pregrowth_layer) {
                b.offset = h.offset;
                b.disconnected = h.disconnected;
                b.ends_apart = h.ends_apart;
                b.jump_m = h.jump_m;
                z_top = std::isfinite(h.z_ref_m) ? h.z_ref_m : 0.0;
            }
        b.torn_through = b.ends_apart;
        for (const HorizonRecord& h : e.horizons)
            if (h.package == 0 && std::isfinite(h.z_ref_m) && h.z_ref_m > z_top - torn_depth_m && !h.ends_apart)
                b.torn_through = false;
        out.push_back(b);
    }
    return out;
}

//! The first entry's pregrowth horizons: the noise floor, and the bonded blocks of the top one.
void first_entry(const MetricsEntry& first, RunSummary& s)
{
    std::vector<double> p95, width;
    for (const HorizonRecord& h : first.horizons)
        if (h.package == 0) {
            if (std::isfinite(h.limb_dip_p95_deg)) p95.push_back(h.limb_dip_p95_deg);
            width.push_back(h.width_m);
        }
    s.noise_floor = NoiseFloor{first.slip_m, median_of(p95),
                               p95.empty() ? metrics_nan : *std::max_element(p95.begin(), p95.end()), median_of(width)};
    // how many bonded blocks the top pregrowth horizon starts in (1: one piece; docs/metrics.md)
    for (const HorizonRecord& h : first.horizons)
        if (h.layer == first.top_pregrowth_layer && h.package == 0 && h.bonds.bonds > 0)
            s.top_pregrowth_bonded_blocks_at_start = h.bonds.blocks;
}

}  // namespace

const HorizonRecord* steepest_pregrowth(const MetricsEntry& entry)
{
    const HorizonRecord* best = nullptr;
    for (const HorizonRecord& h : entry.horizons)
        if (h.package == 0 && std::isfinite(h.limb_dip_p95_deg) &&
            (!best || h.limb_dip_p95_deg > best->limb_dip_p95_deg))
            best = &h;
    return best;
}

RunGeometry run_geometry(const FaultFoldSpec& ff)
{
    const bool right = ff.hanging_wall_right;
    const double tip = ff.tip_x < 0 ? 0.5 * ff.width : ff.tip_x;
    return RunGeometry{ff.width,
                       ff.height,
                       tip,
                       ff.dip,
                       right ? "right" : "left",
                       right ? tip : ff.width - tip,
                       right ? "as in the run" : "mirrored: x' = width - x (hanging wall on the right)"};
}

AnalysisSettings analysis_settings(const HorizonOptions& ho, const MetricOptions& mo, double strain_window_m)
{
    AnalysisSettings s;
    s.threshold_deg = mo.threshold_deg;
    s.sensitivity_deg = mo.sensitivity_deg;
    s.bin_width_m = ho.bin_width;
    s.offset_threshold_m = 2.0 * ho.bin_width;
    s.dip_baseline_m = 2.0 * mo.dip_half_bins * ho.bin_width;
    s.smooth_bins = ho.smooth_bins;
    s.min_elements = ho.min_elements;
    s.dip_half_bins = mo.dip_half_bins;
    s.far_field_m = mo.far_field;
    s.growth_far_field_m = mo.growth_far_field;
    s.growth_window_m = mo.growth_window;
    s.growth_fault_reach_m = mo.growth_fault_reach;
    s.fault_dip_reach_m = mo.fault_dip_reach;
    s.strain_window_m = strain_window_m;
    s.bond_band_surface_depth_m = mo.bond_band_surface_depth;
    return s;
}

MetricsEntry metrics_entry(const FrameMetrics& fm, bool snapshot)
{
    MetricsEntry e;
    e.slip_m = fm.slip;
    e.snapshot = snapshot;
    e.top_pregrowth_layer = fm.top_pregrowth >= 0 ? fm.horizons[static_cast<std::size_t>(fm.top_pregrowth)].layer : -1;
    e.top_pregrowth_offset = fm.top_pregrowth_offset;
    e.tip_height_m = fm.tip_height;
    e.tip_layer = fm.tip_layer;
    e.highest_offset_height_m = fm.highest_offset_height;
    e.highest_offset_layer = fm.highest_offset_layer;
    e.highest_offset_growth_layer = fm.highest_offset_growth_layer;
    e.widening = fm.widening;
    e.widening_fit = fm.widening_fit;
    e.max_syncline_width_m = fm.max_syncline_width_m;
    e.max_anticline_width_m = fm.max_anticline_width_m;
    e.bond_band = fm.bond_band;
    for (std::size_t k = 0; k < fm.horizons.size(); ++k)
        e.horizons.push_back(horizon_record(fm.horizons[k], fm.metrics[k], fm.bonds[k], snapshot));
    e.growth = fm.growth;
    for (GrowthMetrics& g : e.growth) g.thickness.clear();  // not written
    return e;
}

namespace {

//! P/S of a tip-height series: the least-squares slope through the origin of the advance along the fault,
//! running max(height) / sin(dip), against slip, over the entries with 0 < slip <= `until`; NaN without one.
double ps_through_origin(const SlipSeries& heights, double dip_deg, double until)
{
    double sh = 0.0, ss = 0.0, envelope = 0.0;
    for (const auto& [slip, height] : heights) {
        envelope = std::max(envelope, height);
        if (!(slip > 0) || slip > until) continue;
        sh += slip * envelope / std::sin(dip_deg * M_PI / 180);
        ss += slip * slip;
    }
    return ss > 0 ? sh / ss : metrics_nan;
}

//! The P/S ratios of docs/metrics.md: from the offset tip, the strain tip and the broken-bond band up to the
//! breach (`breach`; NaN: every entry), and the one a breach implies (the top pregrowth horizon's height at
//! the breach entry, along the fault, over the breach slip).
PropagationToSlip propagation_to_slip(const std::vector<MetricsEntry>& entries, double dip_deg, double breach)
{
    PropagationToSlip p;
    const double until = std::isfinite(breach) ? breach : std::numeric_limits<double>::infinity();
    SlipSeries offset, strain, band;
    for (const MetricsEntry& e : entries) {
        offset.push_back({e.slip_m, e.tip_height_m});
        if (e.strain_tip && e.strain_tip->tip.found) strain.push_back({e.slip_m, e.strain_tip->tip.y});
        if (std::isfinite(e.bond_band.y)) band.push_back({e.slip_m, e.bond_band.y});
    }
    p.tip_height = ps_through_origin(offset, dip_deg, until);
    p.strain_tip = ps_through_origin(strain, dip_deg, until);
    p.bond_band = ps_through_origin(band, dip_deg, until);
    if (std::isfinite(breach) && breach > 0)
        for (const MetricsEntry& e : entries)
            if (e.slip_m == breach)
                for (const HorizonRecord& h : e.horizons)
                    if (h.layer == e.top_pregrowth_layer && std::isfinite(h.z_ref_m))
                        p.breach = h.z_ref_m / std::sin(dip_deg * M_PI / 180) / breach;
    return p;
}

}  // namespace

RunSummary summarise_run(std::vector<MetricsEntry>& entries, const RunGeometry& geometry, double bin_width_m,
                         double threshold_deg, const BreachCriterion& bc)
{
    RunSummary s;
    s.geometry = geometry;
    s.bin_width_m = bin_width_m;
    s.threshold_deg = threshold_deg;
    double envelope = 0.0;  // running maximum of the tip height
    for (MetricsEntry& e : entries) e.tip_height_envelope_m = envelope = std::max(envelope, e.tip_height_m);
    const BreachResult br = find_breach(breach_samples(entries, bc.torn_depth_m), bc);
    for (std::size_t k = 0; k < entries.size(); ++k) {
        entries[k].top_pregrowth_breach_evidence = br.evidence[k];
        entries[k].breached = br.index >= 0 && static_cast<int>(k) >= br.index;
    }
    const double breach = br.slip_m;
    const bool breached = std::isfinite(breach);
    s.breach_slip_m = breach;
    s.breach_slip_snapshots_m = br.slip_snapshots_m;
    s.breach_criterion = BreachRecord{bc.min_offset_m, bc.torn_depth_m,       bc.persist,        br.first_offset_m,
                                      br.split_slip_m, br.untorn_step_slip_m, br.torn_top_slip_m};
    // the cross-check: the broken-bond band reaches the top pregrowth horizon, persisting like the breach
    std::vector<bool> band_at_top;
    for (const MetricsEntry& e : entries) {
        s.bond_band_available = s.bond_band_available || e.bond_band.available;
        band_at_top.push_back(e.bond_band.at_top);
    }
    const int band_breach = first_persistent(band_at_top, bc.persist);
    if (band_breach >= 0) s.bond_band_breach_slip_m = entries[static_cast<std::size_t>(band_breach)].slip_m;
    // the first entry (normally slip 0, before faulting): what noise alone gives
    if (!entries.empty()) first_entry(entries.front(), s);
    s.at_250m = dip_profile_at(entries, 250.0);
    s.at_750m = dip_profile_at(entries, 750.0);

    // tip height vs slip, and its slope before breaching (propagation-to-slip ratio P/S)
    std::vector<double> xs, ys;
    for (const MetricsEntry& e : entries) {
        s.tip_height_vs_slip.push_back({e.slip_m, e.tip_height_m});
        if (std::isfinite(e.bond_band.y)) s.bond_band_height_vs_slip.push_back({e.slip_m, e.bond_band.y});
        if (e.strain_tip && e.strain_tip->tip.found)
            s.strain_tip_height_vs_slip.push_back({e.slip_m, e.strain_tip->tip.y});
        if (!breached || e.slip_m < breach) xs.push_back(e.slip_m), ys.push_back(e.tip_height_envelope_m);
    }
    s.propagation_to_slip = fit_line(xs, ys).slope;  // slope of the tip-height envelope vs slip before breaching
    s.ps = propagation_to_slip(entries, geometry.dip_deg, breached ? breach : metrics_nan);

    // HW syncline / FW anticline after breaching; the final state
    double syn = -1, anti = -1;
    for (const MetricsEntry& e : entries) {
        if (!breached || e.slip_m < breach) continue;
        if (std::isfinite(e.max_syncline_width_m)) syn = std::max(syn, e.max_syncline_width_m);
        if (std::isfinite(e.max_anticline_width_m)) anti = std::max(anti, e.max_anticline_width_m);
    }
    s.max_syncline_width_after_breach_m = syn >= 0 ? syn : metrics_nan;
    s.max_anticline_width_after_breach_m = anti >= 0 ? anti : metrics_nan;
    if (!entries.empty()) {
        const MetricsEntry& last = entries.back();
        s.final_entry = FinalEntry{{last.slip_m, last.growth},
                                   last.max_syncline_width_m,
                                   last.max_anticline_width_m,
                                   last.widening,
                                   last.widening_fit};
    }
    // growth ratios at each snapshot
    for (const MetricsEntry& e : entries)
        if (e.snapshot && !e.growth.empty()) s.growth_at_snapshots.push_back({e.slip_m, e.growth});
    return s;
}

namespace {

//! Growth layer -> the slip of the first entry that has its horizon: its deposition, to within the frame spacing.
std::map<int, double> growth_deposition_slips(const RunMetrics& m)
{
    std::map<int, double> deposited;
    for (const MetricsEntry& e : m.entries)
        for (const HorizonRecord& h : e.horizons)
            if (h.package > 0) deposited.emplace(h.layer, e.slip_m);
    return deposited;
}

}  // namespace

GrowthAngles growth_angles(const RunMetrics& m)
{
    GrowthAngles a;
    if (m.entries.empty()) return a;
    const MetricsEntry& last = m.entries.back();
    double top = metrics_nan;
    for (const HorizonRecord& h : last.horizons)
        if (h.package == 0 && h.layer == last.top_pregrowth_layer) top = h.hw_fault_dip_deg;
    if (!std::isfinite(top)) return a;
    const std::map<int, double> deposited = growth_deposition_slips(m);
    std::vector<std::pair<std::pair<double, int>, double>> growth;  // ((deposition slip, layer), dip)
    for (const HorizonRecord& h : last.horizons)
        if (h.package > 0 && std::isfinite(h.hw_fault_dip_deg))
            growth.push_back({{deposited.at(h.layer), h.layer}, h.hw_fault_dip_deg});
    if (growth.empty()) return a;
    std::sort(growth.begin(), growth.end());
    a.to_oldest_deg = top - growth.front().second;
    a.to_youngest_deg = top - growth.back().second;
    return a;
}

GrowthFanning growth_fanning(const RunMetrics& m)
{
    GrowthFanning f;
    if (m.entries.empty()) return f;
    const std::map<int, double> deposited = growth_deposition_slips(m);
    std::vector<double> age_km, dip;
    for (const HorizonRecord& h : m.entries.back().horizons)
        if (h.package > 0 && std::isfinite(h.hw_fault_dip_deg)) {
            age_km.push_back(deposited.at(h.layer) / 1000.0);
            dip.push_back(h.hw_fault_dip_deg);
        }
    f.horizons = static_cast<int>(dip.size());
    if (f.horizons < 3) return f;
    const LineFit line = fit_line(age_km, dip);
    f.slope_deg_per_km = line.slope;
    f.r = line.r;
    return f;
}

}  // namespace stratadem
