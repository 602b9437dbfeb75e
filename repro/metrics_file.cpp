//! \file metrics_file.cpp  The keys of metrics.json (see metrics_file.hpp). Each record has one `fields`
//! function that names its keys; the writer and the reader both go through it, so the two cannot drift.
#include "repro/json_number.hpp"
#include "repro/metrics_file.hpp"

#include "core/io/atomic_file.hpp"
#include "core/io/text_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

using nlohmann::json;

namespace stratadem {
namespace {

constexpr char format_key[] = "format", format_name[] = "stratadem-metrics-1", entries_key[] = "entries";
// the keys that name an entry's quantity where the summary repeats it
constexpr char slip_key[] = "slip_m", growth_key[] = "growth", widening_key[] = "widening",
               widening_fit_key[] = "widening_fit", syncline_key[] = "max_syncline_width_m",
               anticline_key[] = "max_anticline_width_m", top_offset_key[] = "top_pregrowth_offset",
               bin_width_key[] = "bin_width_m", threshold_key[] = "threshold_deg";

using Pair = std::array<double, 2>;

// ---- values: put writes one, get reads one (a value it does not find leaves the default; a number, NaN)

template <class Io> void fields(Io& io, TanhFit& f);
template <class Io> void fields(Io& io, HorizonBrief& h);
template <class Io> void fields(Io& io, HorizonProfile& p);
template <class Io> void fields(Io& io, HorizonRecord& h);
template <class Io> void fields(Io& io, WideningFit& w);
template <class Io> void fields(Io& io, GrowthMetrics& g);
template <class Io> void fields(Io& io, BondBand& b);
template <class Io> void fields(Io& io, EntryStrainTip& s);
template <class Io> void fields(Io& io, MetricsEntry& e);
template <class Io> void fields(Io& io, RunGeometry& g);
template <class Io> void fields(Io& io, BreachRecord& b);
template <class Io> void fields(Io& io, NoiseFloor& n);
template <class Io> void fields(Io& io, DipProfileAt& d);
template <class Io> void fields(Io& io, GrowthAtSlip& g);
template <class Io> void fields(Io& io, FinalEntry& f);
template <class Io> void fields(Io& io, PropagationToSlip& p);
template <class Io> void fields(Io& io, RunSummary& s);
template <class Io> void fields(Io& io, AnalysisSettings& o);
template <class Io> void fields(Io& io, RunMetrics& m);

json put(double v);
json put(int v);
json put(bool v);
json put(const std::string& v);
json put(const Pair& v);
json put(const WidthsByThreshold& v);
template <class T> json put(const std::vector<T>& v);
template <class T> json put(const std::optional<T>& v);
template <class T> json put(const T& record);

void get(const json& j, double& v);
void get(const json& j, int& v);
void get(const json& j, bool& v);
void get(const json& j, std::string& v);
void get(const json& j, Pair& v);
void get(const json& j, WidthsByThreshold& v);
template <class T> void get(const json& j, std::vector<T>& v);
template <class T> void get(const json& j, std::optional<T>& v);
template <class T> void get(const json& j, T& record);

template <class T> bool empty(const T& v)
{
    return !v.has_value();
}
template <class T> bool empty(const std::vector<T>& v)
{
    return v.empty();
}
bool empty(const std::string& v)
{
    return v.empty();
}

struct Writer {
    json& j;
    template <class T> void operator()(const char* key, const T& v) { j[key] = put(v); }
    template <class T> void unless_empty(const char* key, const T& v)
    {
        if (!empty(v)) (*this)(key, v);
    }
};

struct Reader {
    const json& j;
    template <class T> void operator()(const char* key, T& v)
    {
        static const json none;
        const auto it = j.find(key);  // end() too when j is not an object
        get(it == j.end() ? none : *it, v);
    }
    template <class T> void unless_empty(const char* key, T& v) { (*this)(key, v); }
};

json put(double v)
{
    return json_number(v);
}
json put(int v)
{
    return v;
}
json put(bool v)
{
    return v;
}
json put(const std::string& v)
{
    return v;
}
json put(const Pair& v)
{
    return json::array({put(v[0]), put(v[1])});
}
json put(const WidthsByThreshold& v)
{
    json j = json::object();
    for (const auto& [threshold, width] : v) {
        char key[32];
        std::snprintf(key, sizeof key, "%g", threshold);
        j[key] = put(width);
    }
    return j;
}
template <class T> json put(const std::vector<T>& v)
{
    json j = json::array();
    for (const T& x : v) j.push_back(put(x));
    return j;
}
template <class T> json put(const std::optional<T>& v)
{
    return v ? put(*v) : json(nullptr);
}
template <class T> json put(const T& record)
{
    json j = json::object();
    Writer w{j};
    fields(w, const_cast<T&>(record));  // the writer only reads the fields
    return j;
}

void get(const json& j, double& v)
{
    v = j.is_number() ? j.get<double>() : metrics_nan;
}
void get(const json& j, int& v)
{
    if (j.is_number_integer()) v = j.get<int>();
}
void get(const json& j, bool& v)
{
    if (j.is_boolean()) v = j.get<bool>();
}
void get(const json& j, std::string& v)
{
    if (j.is_string()) v = j.get<std::string>();
}
void get(const json& j, Pair& v)
{
    for (std::size_t k = 0; k < 2; ++k) get(j.is_array() && j.size() == 2 ? j[k] : json(), v[k]);
}
void get(const json& j, WidthsByThreshold& v)
{
    v.clear();
    if (!j.is_object()) return;
    for (auto it = j.begin(); it != j.end(); ++it) {
        double width = 0;
        get(it.value(), width);
        v.emplace_back(std::strtod(it.key().c_str(), nullptr), width);
    }
}
template <class T> void get(const json& j, std::vector<T>& v)
{
    v.clear();
    if (!j.is_array()) return;
    for (const json& x : j) {
        T t{};
        get(x, t);
        v.push_back(std::move(t));
    }
}
template <class T> void get(const json& j, std::optional<T>& v)
{
    v.reset();
    if (j.is_null()) return;
    T t{};
    get(j, t);
    v = std::move(t);
}
template <class T> void get(const json& j, T& record)
{
    Reader r{j};
    fields(r, record);
}

// ---- the records

template <class Io> void fields(Io& io, TanhFit& f)
{
    io("x_c_m", f.x_c);
    io("w_m", f.w);
    io("amplitude_m", f.amplitude);
    io("slope", f.slope);
    io("rms_m", f.rms);
    io("limb_dip_deg", f.limb_dip_deg);
    io("width_m", f.width_m);
    io("widths_m", f.widths);
    io("significant", f.significant);
}

template <class Io> void fields(Io& io, HorizonBrief& h)
{
    io("layer", h.layer);
    io("z_ref_m", h.z_ref_m);
    io("limb_dip_p95_deg", h.limb_dip_p95_deg);
    io("limb_dip_max_deg", h.limb_dip_max_deg);
    io("limb_dip_mean_deg", h.limb_dip_mean_deg);
    io("width_m", h.width_m);
    io("widths_m", h.widths_m);
    io("tanh_fit", h.tanh_fit);
    io("offset", h.offset);
}

template <class Io> void fields(Io& io, HorizonProfile& p)
{
    io("x0_m", p.x0_m);
    io("dx_m", p.dx_m);
    io("split", p.split);
    io("z_m", p.z_m);
    io("z_raw_m", p.z_raw_m);
    io("dip_deg", p.dip_deg);
}

template <class Io> void fields(Io& io, HorizonRecord& h)
{
    fields(io, static_cast<HorizonBrief&>(h));
    io("package", h.package);
    io.unless_empty("merged_layers", h.merged_layers);
    io("regional_dip_deg", h.regional_dip_deg);
    io("limb_x_m", h.limb_x_m);
    io("zone_m", h.zone_m);
    io("jumped", h.jumped);
    io("disconnected", h.disconnected);
    io("ends_apart", h.ends_apart);
    io("components", h.components);
    io("bonds", h.bonds.bonds);
    io("broken_bonds", h.bonds.broken);
    io("broken_bonds_in_band", h.bonds.in_band);
    io("bonded_blocks", h.bonds.blocks);
    io("jump_m", h.jump_m);
    io("split_x_m", h.split_x_m);
    io("throw_m", h.throw_m);
    io("z_fault_fw_m", h.z_fault_fw_m);
    io("z_fault_hw_m", h.z_fault_hw_m);
    io("hw_fault_dip_deg", h.hw_fault_dip_deg);
    io("syncline_width_m", h.syncline_width_m);
    io("anticline_width_m", h.anticline_width_m);
    io.unless_empty("profile", h.profile);
}

template <class Io> void fields(Io& io, WideningFit& w)
{
    io("n", w.n);
    io("slope", w.slope);
    io("intercept_m", w.intercept);
    io("r", w.r);
    io("widens_upward", w.widens_upward);
}

template <class Io> void fields(Io& io, GrowthMetrics& g)
{
    io("package", g.package);
    io("fault_x_m", g.fault_x);
    io("fault_from_pregrowth", g.fault_from_pregrowth);
    io("t_ff_m", g.t_ff);
    io("t_min_m", g.t_min);
    io("t_max_m", g.t_max);
    io("t_min_ratio", g.t_min_ratio);
    io("t_max_ratio", g.t_max_ratio);
    io("t_hw_m", g.t_hw);
    io("t_fw_m", g.t_fw);
    io("expansion_index", g.expansion_index);
}

template <class Io> void fields(Io& io, BondBand& b)
{
    io("available", b.available);
    io("broken", b.broken);
    io("band_size", b.band_size);
    io("x_m", b.x);
    io("y_m", b.y);
    io("top_depth_m", b.top_depth);
    io("at_top", b.at_top);
}

template <class Io> void fields(Io& io, EntryStrainTip& s)
{
    io("found", s.tip.found);
    io("x_m", s.tip.x);
    io("y_m", s.tip.y);
    io("threshold", s.tip.threshold);
    io("band_size", s.tip.band_size);
    io("from_slip_m", s.from_slip_m);
}

template <class Io> void fields(Io& io, MetricsEntry& e)
{
    io(slip_key, e.slip_m);
    io("file", e.file);
    io("snapshot", e.snapshot);
    io("top_pregrowth_layer", e.top_pregrowth_layer);
    io(top_offset_key, e.top_pregrowth_offset);
    io("tip_height_m", e.tip_height_m);
    io("tip_layer", e.tip_layer);
    io("tip_height_envelope_m", e.tip_height_envelope_m);
    io("highest_offset_height_m", e.highest_offset_height_m);
    io("highest_offset_layer", e.highest_offset_layer);
    io("highest_offset_growth_layer", e.highest_offset_growth_layer);
    io(widening_key, e.widening);
    io(widening_fit_key, e.widening_fit);
    io(syncline_key, e.max_syncline_width_m);
    io(anticline_key, e.max_anticline_width_m);
    io("bond_band", e.bond_band);
    io("horizons", e.horizons);
    io(growth_key, e.growth);
    io.unless_empty("strain_tip", e.strain_tip);
    io.unless_empty("strain_map", e.strain_map);
    io("top_pregrowth_breach_evidence", e.top_pregrowth_breach_evidence);
    io("breached", e.breached);
}

template <class Io> void fields(Io& io, RunGeometry& g)
{
    io("width_m", g.width_m);
    io("height_m", g.height_m);
    io("tip_x_m", g.tip_x_m);
    io("dip_deg", g.dip_deg);
    io("hanging_wall", g.hanging_wall);
    io("canonical_tip_x_m", g.canonical_tip_x_m);
    io("x_frame", g.x_frame);
}

template <class Io> void fields(Io& io, BreachRecord& b)
{
    io("min_offset_m", b.min_offset_m);
    io("persist_entries", b.persist_entries);
    io("first_offset_slip_m", b.first_offset_slip_m);
    io("split_slip_m", b.split_slip_m);
    io("torn_depth_m", b.torn_depth_m);
    io("untorn_step_slip_m", b.untorn_step_slip_m);
    io("torn_top_slip_m", b.torn_top_slip_m);
}

template <class Io> void fields(Io& io, NoiseFloor& n)
{
    io(slip_key, n.slip_m);
    io("median_limb_dip_p95_deg", n.median_limb_dip_p95_deg);
    io("max_limb_dip_p95_deg", n.max_limb_dip_p95_deg);
    io("median_width_m", n.median_width_m);
}

template <class Io> void fields(Io& io, DipProfileAt& d)
{
    io(slip_key, d.slip_m);
    io("pregrowth", d.pregrowth);
    io("max_limb_dip_p95_deg", d.max_limb_dip_p95_deg);
    io("max_limb_dip_p95_layer", d.max_limb_dip_p95_layer);
    io("max_limb_dip_max_deg", d.max_limb_dip_max_deg);
    io(widening_key, d.widening);
    io(widening_fit_key, d.widening_fit);
    io(top_offset_key, d.top_pregrowth_offset);
}

template <class Io> void fields(Io& io, GrowthAtSlip& g)
{
    io(slip_key, g.slip_m);
    io(growth_key, g.growth);
}

template <class Io> void fields(Io& io, FinalEntry& f)
{
    fields(io, static_cast<GrowthAtSlip&>(f));
    io(syncline_key, f.max_syncline_width_m);
    io(anticline_key, f.max_anticline_width_m);
    io(widening_key, f.widening);
    io(widening_fit_key, f.widening_fit);
}

template <class Io> void fields(Io& io, PropagationToSlip& p)
{
    io("tip_height", p.tip_height);
    io("strain_tip", p.strain_tip);
    io("bond_band", p.bond_band);
    io("breach", p.breach);
}

template <class Io> void fields(Io& io, RunSummary& s)
{
    io("geometry", s.geometry);
    io(bin_width_key, s.bin_width_m);
    io(threshold_key, s.threshold_deg);
    io("breach_slip_m", s.breach_slip_m);
    io("breach_slip_snapshots_m", s.breach_slip_snapshots_m);
    io("breach_criterion", s.breach_criterion);
    io("bond_band_available", s.bond_band_available);
    io("bond_band_breach_slip_m", s.bond_band_breach_slip_m);
    io.unless_empty("noise_floor", s.noise_floor);
    io("top_pregrowth_bonded_blocks_at_start", s.top_pregrowth_bonded_blocks_at_start);
    io("at_250m", s.at_250m);
    io("at_750m", s.at_750m);
    io("tip_height_vs_slip", s.tip_height_vs_slip);
    io("strain_tip_height_vs_slip", s.strain_tip_height_vs_slip);
    io("bond_band_height_vs_slip", s.bond_band_height_vs_slip);
    io("propagation_to_slip", s.propagation_to_slip);
    io("ps", s.ps);
    io("max_syncline_width_after_breach_m", s.max_syncline_width_after_breach_m);
    io("max_anticline_width_after_breach_m", s.max_anticline_width_after_breach_m);
    io.unless_empty("final", s.final_entry);
    io("growth_at_snapshots", s.growth_at_snapshots);
}

template <class Io> void fields(Io& io, AnalysisSettings& o)
{
    io(threshold_key, o.threshold_deg);
    io("sensitivity_deg", o.sensitivity_deg);
    io(bin_width_key, o.bin_width_m);
    io("smooth_bins", o.smooth_bins);
    io("min_elements", o.min_elements);
    io("offset_threshold_m", o.offset_threshold_m);
    io("dip_half_bins", o.dip_half_bins);
    io("dip_baseline_m", o.dip_baseline_m);
    io("far_field_m", o.far_field_m);
    io("growth_far_field_m", o.growth_far_field_m);
    io("growth_window_m", o.growth_window_m);
    io("growth_fault_reach_m", o.growth_fault_reach_m);
    io("fault_dip_reach_m", o.fault_dip_reach_m);
    io("strain_window_m", o.strain_window_m);
    io("bond_band_surface_depth_m", o.bond_band_surface_depth_m);
}

template <class Io> void fields(Io& io, RunMetrics& m)
{
    io("run_dir", m.run_dir);
    io("scene", m.scene);
    io("options", m.options);
    io("summary", m.summary);
    io(entries_key, m.entries);
}

}  // namespace

json metrics_json(const RunMetrics& metrics)
{
    json j = put(metrics);
    j[format_key] = format_name;
    return j;
}

RunMetrics metrics_from_json(const json& j)
{
    if (!j.is_object() || !j.contains(entries_key))
        throw std::invalid_argument(std::string("not a metrics file: no \"") + entries_key + "\"");
    RunMetrics m;
    get(j, m);
    return m;
}

void write_metrics_file(const std::string& path, const RunMetrics& metrics)
{
    write_file_atomically(path, metrics_json(metrics).dump(1) + "\n");
}

RunMetrics read_metrics_file(const std::string& path)
{
    return metrics_from_json(json::parse(read_text_file(path)));
}

}  // namespace stratadem
