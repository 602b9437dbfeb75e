//! \file ensemble.cpp  Member states and the aggregation of an ensemble's metrics (see ensemble.hpp).
#include "repro/json_number.hpp"
#include "repro/ensemble.hpp"

#include "repro/horizons.hpp"
#include "repro/onlap.hpp"
#include "repro/run_summary.hpp"
#include "repro/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<const HorizonRecord*> pregrowth(const MetricsEntry& entry)
{
    std::vector<const HorizonRecord*> out;
    for (const HorizonRecord& h : entry.horizons)
        if (h.package == 0) out.push_back(&h);
    return out;
}

const HorizonRecord* top_pregrowth(const MetricsEntry& entry)
{
    for (const HorizonRecord* h : pregrowth(entry))
        if (h->layer == entry.top_pregrowth_layer) return h;
    return nullptr;
}

//! A value of the top pregrowth horizon; NaN when there is none.
double of_top(const MetricsEntry& entry, double HorizonRecord::*value)
{
    const HorizonRecord* h = top_pregrowth(entry);
    return h ? h->*value : kNaN;
}

//! Max over the pregrowth horizons of f (NaN values skipped; NaN when none).
double max_over_pregrowth(const MetricsEntry& entry, const std::function<double(const HorizonRecord&)>& f)
{
    double best = kNaN;
    for (const HorizonRecord* h : pregrowth(entry)) {
        const double v = f(*h);
        if (std::isfinite(v) && !(v <= best)) best = v;
    }
    return best;
}

//! A tanh-fit value of a horizon, only for a significant fit.
double tanh_value(const HorizonRecord& h, double TanhFit::*value)
{
    return h.tanh_fit && h.tanh_fit->significant ? *h.tanh_fit.*value : kNaN;
}

double growth_value(const MetricsEntry& entry, int package, double GrowthMetrics::*value)
{
    for (const GrowthMetrics& g : entry.growth)
        if (g.package == package) return g.*value;
    return kNaN;
}

//! Median over the horizons of one package of a per-horizon value (NaN values skipped; NaN when none).
double median_over_package(const MetricsEntry& entry, int package, double HorizonRecord::*value)
{
    std::vector<double> v;
    for (const HorizonRecord& h : entry.horizons)
        if (h.package == package) v.push_back(h.*value);
    return median_of(v);
}

//! Median over the horizons of one package of how far short of the fault (the top pregrowth horizon's split_x)
//! each ends on the hanging-wall side (repro/onlap.hpp; NaN values skipped; NaN when none).
double median_onlap_of_package(const MetricsEntry& entry, int package)
{
    const double fault_x = of_top(entry, &HorizonRecord::split_x_m);
    std::vector<double> v;
    for (const HorizonRecord& h : entry.horizons)
        if (h.package == package) v.push_back(onlap_distance_m(h, fault_x));
    return median_of(v);
}

using EntryFn = std::function<double(const MetricsEntry&)>;

struct EntryMetric {
    EnsembleMetricInfo info;
    EntryFn f;
};

const std::vector<EntryMetric>& entry_table()
{
    static const std::vector<EntryMetric> table = [] {
        std::vector<EntryMetric> t;
        auto add = [&](const char* key, const char* unit, const char* what, EntryFn f) {
            t.push_back({{key, unit, what}, std::move(f)});
        };
        using E = const MetricsEntry&;
        using H = const HorizonRecord&;
        add("slip_m", "m", "slip of the entry used (nearest to the target slip)", [](E e) { return e.slip_m; });
        add("max_limb_dip_p95_deg", "deg", "max over pregrowth horizons of the 95th-percentile limb dip |θ − θ_r|",
            [](E e) { return max_over_pregrowth(e, [](H h) { return h.limb_dip_p95_deg; }); });
        add("max_limb_dip_p95_height_m", "m",
            "regional height z_ref of the pregrowth horizon with the largest p95 limb dip (the first of equals): "
            "below the top horizon when the limb steepens downward",
            [](E e) {
                const HorizonRecord* h = steepest_pregrowth(e);
                return h ? h->z_ref_m : kNaN;
            });
        add("max_limb_dip_max_deg", "deg", "max over pregrowth horizons of the maximum limb dip",
            [](E e) { return max_over_pregrowth(e, [](H h) { return h.limb_dip_max_deg; }); });
        add("top_limb_dip_p95_deg", "deg", "95th-percentile limb dip of the top pregrowth horizon",
            [](E e) { return of_top(e, &HorizonRecord::limb_dip_p95_deg); });
        add("max_monocline_width_m", "m", "max over pregrowth horizons of the monocline zone width at θ_t",
            [](E e) { return max_over_pregrowth(e, [](H h) { return h.width_m; }); });
        add("top_monocline_width_m", "m", "monocline zone width at θ_t of the top pregrowth horizon",
            [](E e) { return of_top(e, &HorizonRecord::width_m); });
        add("max_tanh_width_m", "m", "max over significant tanh fits (pregrowth) of the model width at θ_t",
            [](E e) { return max_over_pregrowth(e, [](H h) { return tanh_value(h, &TanhFit::width_m); }); });
        add("max_tanh_limb_dip_deg", "deg", "max over significant tanh fits (pregrowth) of the model limb dip",
            [](E e) { return max_over_pregrowth(e, [](H h) { return tanh_value(h, &TanhFit::limb_dip_deg); }); });
        add("tip_height_m", "m", "fault-tip height from horizon continuity", [](E e) { return e.tip_height_m; });
        add("tip_height_envelope_m", "m", "running maximum of the tip height",
            [](E e) { return e.tip_height_envelope_m; });
        add("top_pregrowth_offset", "0/1",
            "top pregrowth horizon offset (jumped or split, drapes included; not the breach criterion); mean = "
            "fraction of members",
            [](E e) { return e.top_pregrowth_offset ? 1.0 : 0.0; });
        add("top_pregrowth_z_m", "m", "regional height z_ref of the top pregrowth horizon",
            [](E e) { return of_top(e, &HorizonRecord::z_ref_m); });
        add("top_pregrowth_throw_m", "m", "throw across the fault of the top pregrowth horizon (offset only)", [](E e) {
            const HorizonRecord* h = top_pregrowth(e);
            return h && h->offset ? h->throw_m : kNaN;
        });
        add("max_syncline_width_m", "m", "max HW syncline width over offset pregrowth horizons",
            [](E e) { return e.max_syncline_width_m; });
        add("max_anticline_width_m", "m", "max FW anticline width over offset pregrowth horizons",
            [](E e) { return e.max_anticline_width_m; });
        add("widening_slope", "m/m", "upward widening: slope of zone width against height (pregrowth)",
            [](E e) { return e.widening.slope; });
        add("widening_fit_slope", "m/m", "upward widening of the significant tanh-fit widths",
            [](E e) { return e.widening_fit.slope; });
        add("top_pregrowth_hw_fault_dip_deg", "deg",
            "bed dip at the fault, HW side, of the top pregrowth horizon (+: upturn, −: turned down to the fault)",
            [](E e) { return of_top(e, &HorizonRecord::hw_fault_dip_deg); });
        for (int p = 1; p <= 2; ++p) {
            const std::string g = "growth" + std::to_string(p) + "_";
            const std::string pkg = "growth package " + std::to_string(p) + ": ";
            t.push_back({{g + "t_min_ratio", "1", pkg + "T_min/T_ff over the HW fold window (thinning < 1)"},
                         [p](E e) { return growth_value(e, p, &GrowthMetrics::t_min_ratio); }});
            t.push_back({{g + "t_max_ratio", "1", pkg + "T_max/T_ff over the HW fold window (thickening > 1)"},
                         [p](E e) { return growth_value(e, p, &GrowthMetrics::t_max_ratio); }});
            t.push_back({{g + "expansion_index", "1", pkg + "expansion index T_HW/T_FW (> 1: thickening into the HW)"},
                         [p](E e) { return growth_value(e, p, &GrowthMetrics::expansion_index); }});
            t.push_back({{g + "hw_fault_dip_deg", "deg",
                          pkg + "median bed dip at the fault, HW side, of its horizons (+: upturn)"},
                         [p](E e) { return median_over_package(e, p, &HorizonRecord::hw_fault_dip_deg); }});
            t.push_back({{g + "onlap_m", "m",
                          pkg + "median over its horizons of how far into the HW short of the fault each ends (+: "
                                "onlap onto the fold; ~0 or -: reaches the fault or runs onto the FW; snapshots only)"},
                         [p](E e) { return median_onlap_of_package(e, p); }});
        }
        return t;
    }();
    return table;
}

//! A quantity of a member file with one record per slip: trishear.json's fits, interface_slip.json's snapshots.
template <class Record> struct RecordMetric {
    EnsembleMetricInfo info;
    double Record::*value;
};

const std::vector<RecordMetric<TrishearFitSummary>>& trishear_table()
{
    static const std::vector<RecordMetric<TrishearFitSummary>> table{
        {{"trishear_ps", "1",
          "trishear fit of the pregrowth horizons (stratadem trishear, docs/trishear.md) at the snapshot nearest "
          "the slip: P/S of the best fit"},
         &TrishearFitSummary::ps},
        {{"trishear_apical_deg", "deg", "trishear fit: apical angle of the best fit"}, &TrishearFitSummary::apical_deg},
        {{"trishear_dip_deg", "deg", "trishear fit: fault dip of the best fit (the basement's when fixed)"},
         &TrishearFitSummary::dip_deg},
        {{"trishear_misfit_m", "m", "trishear fit: RMS distance of the restored horizons to their straight lines"},
         &TrishearFitSummary::misfit_m},
    };
    return table;
}

const std::vector<RecordMetric<InterfaceSlipSummary>>& interface_slip_table()
{
    static const std::vector<RecordMetric<InterfaceSlipSummary>> table{
        {{"interface_up_dip_slip_m", "m",
          "interface slip (stratadem interface-slip, docs/metrics.md) at the snapshot nearest the slip: median over "
          "the pregrowth interfaces of the largest up-dip cumulative slip within 1.5 km of the fault line (the "
          "flexural-slip sense on the limb: upper layer towards the footwall)"},
         &InterfaceSlipSummary::up_dip_m},
        {{"interface_down_dip_slip_m", "m",
          "interface slip: median over the interfaces of the largest down-dip cumulative slip (upper layer towards "
          "the hanging wall) within 1.5 km of the fault line"},
         &InterfaceSlipSummary::down_dip_m},
        {{"interface_slip_zone_width_m", "m",
          "interface slip: median over the interfaces of the width of the slip zone (first to last bin within 1.5 km "
          "of the fault line whose |slip| reaches max(1 m, 1% of the fault slip, 3 x noise); 0 where none)"},
         &InterfaceSlipSummary::zone_width_m},
        {{"interface_slip_zone_widening", "m/m",
          "interface slip: least-squares slope of slip-zone width against interface height"},
         &InterfaceSlipSummary::zone_widening},
        {{"interface_up_dip_zone_width_m", "m",
          "interface slip: median over the interfaces of the width of the up-dip slip zone (the same with -slip: "
          "the zone of flexural-slip activation)"},
         &InterfaceSlipSummary::up_dip_zone_width_m},
        {{"interface_up_dip_zone_widening", "m/m",
          "interface slip: least-squares slope of up-dip slip-zone width against interface height"},
         &InterfaceSlipSummary::up_dip_zone_widening},
        {{"interface_footwall_slide_m", "m",
          "interface slip: the largest |mean slip| of any interface over the footwall far field (the first 1 km): "
          "a slide of the layers above it"},
         &InterfaceSlipSummary::footwall_slide_m},
    };
    return table;
}

const std::vector<RecordMetric<CoverFaultsSummary>>& cover_fault_table()
{
    static const std::vector<RecordMetric<CoverFaultsSummary>> table{
        {{"cover_faults_n", "1",
          "cover faults (stratadem cover-faults, docs/metrics.md) at the snapshot nearest the slip: traces at least "
          "300 m tall of the pregrowth's incremental strain over the last 50 m of slip"},
         &CoverFaultsSummary::faults},
        {{"cover_faults_synthetic_n", "1",
          "cover faults: those dipping towards the hanging wall, like the basement fault"},
         &CoverFaultsSummary::synthetic},
        {{"cover_faults_antithetic_n", "1", "cover faults: those dipping towards the footwall"},
         &CoverFaultsSummary::antithetic},
        {{"cover_faults_reaching_top_n", "1",
          "cover faults: those whose top lies within 200 m of the top of the pregrowth above it"},
         &CoverFaultsSummary::reaching_top},
        {{"cover_faults_antithetic_reaching_top_n", "1", "cover faults: antithetic ones reaching the top"},
         &CoverFaultsSummary::antithetic_reaching_top},
        {{"cover_fault_main_dip_deg", "deg",
          "cover faults: dip of the main fault (the trace carrying most strain), total-least-squares line through "
          "its points"},
         &CoverFaultsSummary::main_dip_deg},
        {{"cover_fault_surface_dip_deg", "deg",
          "cover faults: of the faults reaching the top, the one carrying most strain: its dip over its points "
          "within 500 m of the top of the pregrowth"},
         &CoverFaultsSummary::surface_fault_dip_deg},
    };
    return table;
}

//! Index of the item nearest `slip` (the first of equals) if within `tolerance`, else -1.
int nearest_within(std::size_t n, const std::function<double(std::size_t)>& slip_of, double slip, double tolerance)
{
    int best = -1;
    double best_d = tolerance;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = std::abs(slip_of(i) - slip);
        if (d <= best_d && (best < 0 || d < best_d)) {
            best = static_cast<int>(i);
            best_d = d;
        }
    }
    return best;
}

struct SummaryMetric {
    EnsembleMetricInfo info;
    std::function<double(const RunMetrics&)> f;  //!< of the whole metrics.json
};

const std::vector<SummaryMetric>& summary_table()
{
    static const std::vector<SummaryMetric> table = [] {
        std::vector<SummaryMetric> t;
        auto add = [&](const char* key, const char* unit, const char* what,
                       std::function<double(const RunMetrics&)> f) {
            t.push_back({{key, unit, what}, std::move(f)});
        };
        //! A value of the summary.
        auto of = [](double RunSummary::*value) { return [value](const RunMetrics& m) { return m.summary.*value; }; };
        //! A value of the noise floor; NaN when there is none.
        auto noise = [](double NoiseFloor::*value) {
            return
                [value](const RunMetrics& m) { return m.summary.noise_floor ? *m.summary.noise_floor.*value : kNaN; };
        };
        add("breached", "0/1",
            "the breach criterion fires (a step of half a layer in the top pregrowth horizon, the cover torn through "
            "its top 200 m, persisting; docs/metrics.md); mean = fraction of members",
            [](const RunMetrics& m) { return std::isfinite(m.summary.breach_slip_m) ? 1.0 : 0.0; });
        add("breach_slip_m", "m", "breach slip: the first entry of the persisting breach (breached members)",
            of(&RunSummary::breach_slip_m));
        add("breach_slip_snapshots_m", "m", "breach slip over snapshots only",
            of(&RunSummary::breach_slip_snapshots_m));
        add("bond_band_breached", "0/1",
            "cross-check: the broken-bond band reaches the top pregrowth horizon at some entry (bonded covers); "
            "mean = fraction of members",
            [](const RunMetrics& m) {
                if (!m.summary.bond_band_available) return kNaN;
                return std::isfinite(m.summary.bond_band_breach_slip_m) ? 1.0 : 0.0;
            });
        add("bond_band_breach_slip_m", "m",
            "cross-check breach slip: the broken-bond band reaches the top pregrowth horizon",
            of(&RunSummary::bond_band_breach_slip_m));
        add("top_pregrowth_bonded_blocks_at_start", "1",
            "bonded blocks the top pregrowth horizon starts in (1: one piece; more: joints no bond crosses)",
            [](const RunMetrics& m) {
                const std::optional<int>& b = m.summary.top_pregrowth_bonded_blocks_at_start;
                return b ? static_cast<double>(*b) : kNaN;
            });
        add("propagation_to_slip", "m/m",
            "vertical slope of the tip-height envelope against slip before breaching, with an intercept (older; "
            "not a P/S: see ps_tip_height)",
            of(&RunSummary::propagation_to_slip));
        auto ps = [](double PropagationToSlip::*value) {
            return [value](const RunMetrics& m) { return m.summary.ps.*value; };
        };
        add("ps_tip_height", "1", "P/S: tip-height envelope along the fault against slip, fit through 0, to the breach",
            ps(&PropagationToSlip::tip_height));
        add("ps_strain_tip", "1", "P/S: strain-tip height along the fault against slip, fit through 0, to the breach",
            ps(&PropagationToSlip::strain_tip));
        add("ps_bond_band", "1", "P/S: broken-bond band top along the fault against slip, fit through 0, to the breach",
            ps(&PropagationToSlip::bond_band));
        add("ps_breach", "1", "P/S implied by the breach: top pregrowth height / sin(dip) / breach slip",
            ps(&PropagationToSlip::breach));
        add("max_syncline_width_after_breach_m", "m", "max HW syncline width from the breach on",
            of(&RunSummary::max_syncline_width_after_breach_m));
        add("max_anticline_width_after_breach_m", "m", "max FW anticline width from the breach on",
            of(&RunSummary::max_anticline_width_after_breach_m));
        add("noise_floor_median_limb_dip_p95_deg", "deg", "slip-0 median p95 limb dip (noise floor)",
            noise(&NoiseFloor::median_limb_dip_p95_deg));
        add("noise_floor_max_limb_dip_p95_deg", "deg", "slip-0 max p95 limb dip (noise floor)",
            noise(&NoiseFloor::max_limb_dip_p95_deg));
        add("noise_floor_median_width_m", "m", "slip-0 median zone width (noise floor)",
            noise(&NoiseFloor::median_width_m));
        add("growth_fanning_deg_per_km", "deg/km",
            "fanning of the growth strata at the last entry: slope of each growth horizon's bed dip at the fault "
            "(HW side, + = upturn) against the slip at its deposition (-: older horizons more upturned)",
            [](const RunMetrics& m) { return growth_fanning(m).slope_deg_per_km; });
        add("pregrowth_early_growth_angle_deg", "deg",
            "at the last entry, the bed dip at the fault (HW side) of the top pregrowth horizon minus that of the "
            "oldest growth horizon with one (0: the early growth parallel to the pregrowth)",
            [](const RunMetrics& m) { return growth_angles(m).to_oldest_deg; });
        add("pregrowth_growth_angle_deg", "deg",
            "at the last entry, the bed dip at the fault (HW side) of the top pregrowth horizon minus that of the "
            "youngest growth horizon with one: the angular discordance between pregrowth and growth strata",
            [](const RunMetrics& m) { return growth_angles(m).to_youngest_deg; });
        add("final_slip_m", "m", "slip of the last entry",
            [](const RunMetrics& m) { return m.entries.empty() ? kNaN : m.entries.back().slip_m; });
        return t;
    }();
    return table;
}

json stats_json(const std::vector<double>& values, double confidence)
{
    const SampleStatistics s = describe_sample(values, confidence);
    json j;
    j["n"] = s.n;
    j["missing"] = s.missing;
    j["mean"] = json_number(s.mean);
    j["sd"] = json_number(s.sd);
    j["min"] = json_number(s.min);
    j["max"] = json_number(s.max);
    j["median"] = json_number(s.median);
    j["ci95"] = std::isfinite(s.ci_low) ? json::array({s.ci_low, s.ci_high}) : json(nullptr);
    j["ci95_half_width"] = json_number(s.ci_half_width);
    json v = json::array();
    for (const double x : values) v.push_back(json_number(x));
    j["values"] = v;
    return j;
}

//! Per entry metric: values over the members of the entry chosen by `pick` (index into entries or -1).
json entry_block(const std::vector<EnsembleMember>& members, const std::function<int(const RunMetrics&)>& pick,
                 double confidence)
{
    json block = json::object();
    for (const EntryMetric& m : entry_table()) {
        std::vector<double> values;
        for (const EnsembleMember& mem : members) {
            double v = kNaN;
            if (mem.ok) {
                const int i = pick(mem.metrics);
                if (i >= 0) v = m.f(mem.metrics.entries[static_cast<std::size_t>(i)]);
            }
            values.push_back(v);
        }
        block[m.info.key] = stats_json(values, confidence);
    }
    return block;
}

//! Index of the record of `records` whose slip is nearest `slip` if within `tolerance`, else -1.
template <class Record> int record_near_slip(const std::vector<Record>& records, double slip, double tolerance)
{
    return nearest_within(
        records.size(), [&](std::size_t i) { return records[i].slip_m; }, slip, tolerance);
}

//! True when some member that is ok has records of this kind.
template <class Record>
bool any_records(const std::vector<EnsembleMember>& members, std::vector<Record> EnsembleMember::*records)
{
    for (const EnsembleMember& m : members)
        if (m.ok && !(m.*records).empty()) return true;
    return false;
}

//! Per metric of `table`: values over the members of the record nearest `slip` (within `tolerance`).
template <class Record>
void add_record_block(json& block, const std::vector<EnsembleMember>& members,
                      std::vector<Record> EnsembleMember::*records, const std::vector<RecordMetric<Record>>& table,
                      double slip, double tolerance, double confidence)
{
    for (const RecordMetric<Record>& m : table) {
        std::vector<double> values;
        for (const EnsembleMember& mem : members) {
            double v = kNaN;
            if (mem.ok) {
                const int i = record_near_slip(mem.*records, slip, tolerance);
                if (i >= 0) v = (mem.*records)[static_cast<std::size_t>(i)].*m.value;
            }
            values.push_back(v);
        }
        block[m.info.key] = stats_json(values, confidence);
    }
}

template <class Record> std::vector<EnsembleMetricInfo> infos_of(const std::vector<RecordMetric<Record>>& table)
{
    std::vector<EnsembleMetricInfo> out;
    for (const auto& m : table) out.push_back(m.info);
    return out;
}

std::string fmt(const json& v)
{
    if (!v.is_number()) return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
}

//! One row per metric of `keys` (in that order) that has n > 0 in `block`.
void markdown_table(std::ostringstream& os, const json& block, const std::vector<EnsembleMetricInfo>& keys)
{
    os << "| metric | unit | n | mean | sd | min | median | max | 95% CI of the mean |\n"
       << "|---|---|---:|---:|---:|---:|---:|---:|---|\n";
    int rows = 0;
    for (const EnsembleMetricInfo& k : keys) {
        if (!block.contains(k.key)) continue;
        const json& st = block[k.key];
        if (st.value("n", 0) == 0) continue;
        const std::string ci = st["ci95"].is_array() ? fmt(st["ci95"][0]) + " … " + fmt(st["ci95"][1]) : "–";
        os << "| " << k.key << " | " << k.unit << " | " << st["n"].get<int>() << " | " << fmt(st["mean"]) << " | "
           << fmt(st["sd"]) << " | " << fmt(st["min"]) << " | " << fmt(st["median"]) << " | " << fmt(st["max"]) << " | "
           << ci << " |\n";
        ++rows;
    }
    if (!rows) os << "| (no member has a value) | | | | | | | | |\n";
    os << "\n";
}

}  // namespace

bool log_ends_with_done(const std::string& log_file)
{
    std::ifstream in(log_file);
    if (!in) return false;
    std::string line, last;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    return last.rfind("done:", 0) == 0;
}

MemberState member_state(const std::string& run_dir)
{
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(run_dir, ec))) return MemberState::absent;
    if (!fs::is_directory(run_dir, ec)) return MemberState::incomplete;
    if (!log_ends_with_done((fs::path(run_dir) / "log.txt").string())) return MemberState::incomplete;
    return fs::is_regular_file(fs::path(run_dir) / metrics_file_name, ec) ? MemberState::analysed
                                                                          : MemberState::finished;
}

const char* to_string(MemberState s)
{
    switch (s) {
    case MemberState::absent:
        return "absent";
    case MemberState::incomplete:
        return "incomplete";
    case MemberState::finished:
        return "finished";
    case MemberState::analysed:
        return "analysed";
    }
    return "?";
}

const std::vector<EnsembleMetricInfo>& ensemble_entry_metrics()
{
    static const std::vector<EnsembleMetricInfo> v = [] {
        std::vector<EnsembleMetricInfo> out;
        for (const auto& m : entry_table()) out.push_back(m.info);
        return out;
    }();
    return v;
}

const std::vector<EnsembleMetricInfo>& ensemble_summary_metrics()
{
    static const std::vector<EnsembleMetricInfo> v = [] {
        std::vector<EnsembleMetricInfo> out;
        for (const auto& m : summary_table()) out.push_back(m.info);
        return out;
    }();
    return v;
}

const std::vector<EnsembleMetricInfo>& ensemble_trishear_metrics()
{
    static const std::vector<EnsembleMetricInfo> v = infos_of(trishear_table());
    return v;
}

const std::vector<EnsembleMetricInfo>& ensemble_interface_slip_metrics()
{
    static const std::vector<EnsembleMetricInfo> v = infos_of(interface_slip_table());
    return v;
}

const std::vector<EnsembleMetricInfo>& ensemble_cover_fault_metrics()
{
    static const std::vector<EnsembleMetricInfo> v = infos_of(cover_fault_table());
    return v;
}

double trishear_metric(const TrishearFitSummary& fit, const std::string& key)
{
    for (const auto& m : trishear_table())
        if (m.info.key == key) return fit.*m.value;
    return kNaN;
}

double entry_metric(const MetricsEntry& entry, const std::string& key)
{
    for (const auto& m : entry_table())
        if (m.info.key == key) return m.f(entry);
    return kNaN;
}

double summary_metric(const RunMetrics& metrics, const std::string& key)
{
    for (const auto& m : summary_table())
        if (m.info.key == key) return m.f(metrics);
    return kNaN;
}

int entry_near_slip(const RunMetrics& metrics, double slip, double tolerance)
{
    return nearest_within(
        metrics.entries.size(), [&](std::size_t i) { return metrics.entries[i].slip_m; }, slip, tolerance);
}

int trishear_fit_near_slip(const std::vector<TrishearFitSummary>& fits, double slip, double tolerance)
{
    return record_near_slip(fits, slip, tolerance);
}

json aggregate_ensemble(const EnsembleDescription& d, const std::vector<EnsembleMember>& members)
{
    json out;
    out["format"] = "stratadem-ensemble-1";
    out["scene"] = d.scene;
    out["scene_name"] = d.scene_name;
    out["overrides"] = d.overrides;
    out["first_seed"] = d.first_seed;
    out["seeds"] = d.seeds;
    std::size_t ok = 0;
    json mem = json::array();
    for (const EnsembleMember& m : members) {
        json j;
        j["seed"] = m.seed;
        j["dir"] = m.dir;
        j["status"] = m.ok ? "done" : "failed";
        if (!m.ok) {
            j["failed_step"] = m.failed_step;
            j["exit_status"] = m.exit_status;
            j["log"] = m.log;
        }
        mem.push_back(j);
        ok += m.ok;
    }
    out["members"] = mem;
    out["members_done"] = ok;
    out["complete"] = ok == members.size() && static_cast<int>(members.size()) == d.seeds;
    out["statistics"] = {
        {"confidence", d.confidence},
        {"definition",
         "n: members with a value (missing: undefined or failed); sd: sample standard deviation (n - 1); ci95: "
         "mean -/+ t(0.975, n - 1) sd / sqrt(n), Student t quantile computed exactly; values: per member in seed "
         "order"},
        {"slip_tolerance_m", d.slip_tolerance},
    };
    // the trishear, interface-slip and cover-fault rows only where some member has the file: an ensemble
    // without them keeps its bytes
    const bool trishear = any_records(members, &EnsembleMember::trishear);
    const bool interface_slip = any_records(members, &EnsembleMember::interface_slip);
    const bool cover_faults = any_records(members, &EnsembleMember::cover_faults);
    json defs = json::object();
    auto define = [&defs](const auto& table) {
        for (const auto& m : table) defs[m.info.key] = {{"unit", m.info.unit}, {"description", m.info.description}};
    };
    define(entry_table());
    define(summary_table());
    if (trishear) define(trishear_table());
    if (interface_slip) define(interface_slip_table());
    if (cover_faults) define(cover_fault_table());
    out["definitions"] = defs;

    json at = json::array();
    for (const double slip : d.slips) {
        json a;
        a["slip_m"] = slip;
        a["metrics"] = entry_block(
            members, [&](const RunMetrics& m) { return entry_near_slip(m, slip, d.slip_tolerance); }, d.confidence);
        if (trishear)
            add_record_block(a["metrics"], members, &EnsembleMember::trishear, trishear_table(), slip, d.slip_tolerance,
                             d.confidence);
        if (interface_slip)
            add_record_block(a["metrics"], members, &EnsembleMember::interface_slip, interface_slip_table(), slip,
                             d.slip_tolerance, d.confidence);
        if (cover_faults)
            add_record_block(a["metrics"], members, &EnsembleMember::cover_faults, cover_fault_table(), slip,
                             d.slip_tolerance, d.confidence);
        at.push_back(a);
    }
    out["at_slip"] = at;
    out["final"] = {{"metrics", entry_block(
                                    members, [](const RunMetrics& m) { return static_cast<int>(m.entries.size()) - 1; },
                                    d.confidence)}};
    json summary = json::object();
    for (const SummaryMetric& m : summary_table()) {
        std::vector<double> values;
        for (const EnsembleMember& e : members) values.push_back(e.ok ? m.f(e.metrics) : kNaN);
        summary[m.info.key] = stats_json(values, d.confidence);
    }
    out["summary"] = summary;
    return out;
}

std::string ensemble_markdown(const json& e)
{
    std::ostringstream os;
    os << "# Ensemble: " << e.value("scene_name", std::string("?")) << "\n\n";
    os << "Scene `" << e.value("scene", std::string("?")) << "`";
    if (e.contains("overrides") && !e["overrides"].empty()) {
        os << " with";
        for (const auto& o : e["overrides"]) os << " `--set " << o.get<std::string>() << "`";
    }
    const std::uint64_t s0 = e.value("first_seed", std::uint64_t{0});
    const int n = e.value("seeds", 0);
    os << "; " << n << " seeds (" << s0 << " … " << (s0 + static_cast<std::uint64_t>(n > 0 ? n - 1 : 0)) << "), "
       << e.value("members_done", 0) << " done" << (e.value("complete", false) ? "" : " (**incomplete**)") << ".\n\n";
    if (e.contains("members")) {
        bool any_failed = false;
        for (const auto& m : e["members"]) any_failed |= m.value("status", "") != "done";
        if (any_failed) {
            os << "Failed members:\n\n";
            for (const auto& m : e["members"])
                if (m.value("status", "") != "done")
                    os << "* seed " << m["seed"].get<std::uint64_t>() << ": " << m.value("failed_step", "?")
                       << " exited with status " << m.value("exit_status", 0) << " (log `" << m.value("log", "")
                       << "`)\n";
            os << "\n";
        }
    }
    os << "Statistics over the members with a value (n); sd = sample standard deviation; 95% CI of the mean from "
          "Student's t with n − 1 degrees of freedom.\n\n";
    os << "## Summary metrics\n\n";
    markdown_table(os, e.value("summary", json::object()), ensemble_summary_metrics());
    std::vector<EnsembleMetricInfo> at_slip_keys = ensemble_entry_metrics();
    for (const auto* extra :
         {&ensemble_trishear_metrics(), &ensemble_interface_slip_metrics(), &ensemble_cover_fault_metrics()})
        at_slip_keys.insert(at_slip_keys.end(), extra->begin(), extra->end());
    if (e.contains("at_slip"))
        for (const auto& a : e["at_slip"]) {
            os << "## At " << fmt(a["slip_m"]) << " m of slip\n\n";
            markdown_table(os, a["metrics"], at_slip_keys);  // keys a block lacks are left out
        }
    if (e.contains("final")) {
        os << "## Last entry of each member\n\n";
        markdown_table(os, e["final"]["metrics"], ensemble_entry_metrics());
    }
    os << "## Definitions\n\n";
    for (const auto* list : {&ensemble_summary_metrics(), &ensemble_entry_metrics()})
        for (const EnsembleMetricInfo& k : *list)
            os << "* `" << k.key << "` (" << k.unit << "): " << k.description << "\n";
    const json& defs = e.contains("definitions") ? e["definitions"] : json::object();
    for (const auto* extra :
         {&ensemble_trishear_metrics(), &ensemble_interface_slip_metrics(), &ensemble_cover_fault_metrics()})
        for (const EnsembleMetricInfo& k : *extra)
            if (defs.contains(k.key)) os << "* `" << k.key << "` (" << k.unit << "): " << k.description << "\n";
    return os.str();
}

}  // namespace stratadem
