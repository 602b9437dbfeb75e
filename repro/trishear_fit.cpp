//! \file trishear_fit.cpp  Trishear fitted to a run's pregrowth horizons (trishear_fit.hpp).
#include "repro/trishear_fit.hpp"

#include "repro/tls_line.hpp"

#include "core/io/atomic_file.hpp"
#include "core/io/text_file.hpp"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

//! The keys of trishear.json, for its writer (trishear_fit_json, trishear_document) and its reader
//! (trishear_summaries_from_json) alike.
namespace key {
constexpr char format[] = "format", format_name[] = "stratadem-trishear-1", run_dir[] = "run_dir",
               fix_dip[] = "fix_dip", fits[] = "fits";
// a fit
constexpr char target_slip[] = "target_slip_m", slip[] = "slip_m", layers[] = "layers", best[] = "best",
               misfit[] = "misfit_m", evaluations[] = "evaluations", spread[] = "spread", search[] = "search",
               zone_edges[] = "zone_edges", horizons[] = "horizons";
// best, spread and search
constexpr char tip_x[] = "tip_x_m", tip_y[] = "tip_y_m", final_tip_x[] = "final_tip_x_m",
               final_tip_y[] = "final_tip_y_m", dip[] = "dip_deg", apical[] = "apical_deg",
               hw_fraction[] = "hw_fraction", ps[] = "ps", exponent[] = "exponent", threshold[] = "threshold_m",
               samples[] = "samples", step[] = "step_m";
// a horizon
constexpr char layer[] = "layer", dem[] = "dem", restored[] = "restored", modelled[] = "modelled";
}  // namespace key

//! Whether an entry has horizon profiles (snapshot entries have them).
bool has_profiles(const MetricsEntry& e)
{
    for (const HorizonRecord& h : e.horizons)
        if (h.profile) return true;
    return false;
}

//! The snapshot entry with horizon profiles nearest `target` (the first of equals), or nullptr.
const MetricsEntry* entry_near(const RunMetrics& m, double target)
{
    const MetricsEntry* best = nullptr;
    for (const MetricsEntry& e : m.entries) {
        if (!has_profiles(e)) continue;
        if (!best || std::fabs(e.slip_m - target) < std::fabs(best->slip_m - target)) best = &e;
    }
    return best;
}

//! "250 m", "12.5 m", "250.02 m": a slip as a note writes it.
std::string slip_text(double m)
{
    char b[48];
    std::snprintf(b, sizeof b, "%.6g m", std::round(m * 100) / 100);
    return b;
}

const nlohmann::json& member(const nlohmann::json& j, const char* name)
{
    static const nlohmann::json none;
    if (!j.is_object()) return none;
    const auto it = j.find(name);
    return it == j.end() ? none : *it;
}

double number(const nlohmann::json& j, const char* name)
{
    const nlohmann::json& v = member(j, name);
    return v.is_number() ? v.get<double>() : metrics_nan;
}

TrishearRange range_of(const nlohmann::json& j, const char* name)
{
    const nlohmann::json& v = member(j, name);
    TrishearRange r;
    if (v.is_array() && v.size() == 2) {
        r.min = v[0].is_number() ? v[0].get<double>() : metrics_nan;
        r.max = v[1].is_number() ? v[1].get<double>() : metrics_nan;
    }
    return r;
}

//! The valid bins of a profile, evenly subsampled (by index, both ends kept) to at most `most` points.
TrishearPoints profile_points(const HorizonProfile& p, std::size_t most)
{
    TrishearPoints all;
    for (std::size_t i = 0; i < p.z_m.size(); ++i)
        if (std::isfinite(p.z_m[i])) all.emplace_back(p.x0_m + double(i) * p.dx_m, p.z_m[i]);
    if (most < 2 || all.size() <= most) return all;
    TrishearPoints out;
    for (std::size_t k = 0; k < most; ++k) out.push_back(all[k * (all.size() - 1) / (most - 1)]);
    return out;
}

//! The total-least-squares line of `pts` sampled at the x of `at`.
TrishearPoints line_through(const TrishearPoints& pts, const TrishearPoints& at)
{
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= double(pts.size());
    double sxx = 0, szz = 0, sxz = 0;
    for (const auto& p : pts) {
        const Eigen::Vector2d d = p - mean;
        sxx += d.x() * d.x(), szz += d.y() * d.y(), sxz += d.x() * d.y();
    }
    const TlsLine tls = tls_line(sxx, szz, sxz);
    const Eigen::Vector2d dir(tls.dir_x, tls.dir_y);
    TrishearPoints out;
    for (const auto& a : at) {
        const double t = std::fabs(dir.x()) > 1e-12 ? (a.x() - mean.x()) / dir.x() : 0.0;
        out.push_back(mean + t * dir);
    }
    return out;
}

nlohmann::json points_json(const TrishearPoints& pts)
{
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : pts) a.push_back({std::round(p.x() * 100) / 100, std::round(p.y() * 100) / 100});
    return a;
}

nlohmann::json range_json(const TrishearRange& r)
{
    return nlohmann::json::array({r.min, r.max});
}

}  // namespace

TrishearInversionOptions trishear_options_for(const RunGeometry& g, double slip_m, const TrishearFitSettings& s)
{
    TrishearInversionOptions o;
    const double reach = g.height_m / std::tan(g.dip_deg * M_PI / 180);  // up-dip projection of the tip at the top
    o.tip_x = TrishearAxis::range(g.canonical_tip_x_m - reach - 300, g.canonical_tip_x_m + 300, 5);
    o.tip_y = TrishearAxis::range(0.0, g.height_m, 5);
    o.dip_deg = s.fix_dip ? TrishearAxis::fixed(g.dip_deg) : TrishearAxis::range(60.0, 80.0, 3);
    o.slip = TrishearAxis::range(0.8 * slip_m, 1.2 * slip_m, 3);
    // wider than invert_trishear's defaults: the DEM's early folds need P/S above 6 (a bonded cover's strain
    // tip runs ahead at 5-6) and apical angles below 20 degrees
    o.ps = TrishearAxis::range(0.0, 10.0, 21);
    o.apical_deg = TrishearAxis::range(10.0, 120.0, 12);
    o.step_m = s.step_m;
    o.max_points_per_horizon = 0;  // subsampled here, per horizon
    o.normal = true;
    return o;
}

TrishearFit fit_trishear(const RunMetrics& m, double target_slip_m, const TrishearFitSettings& s)
{
    const MetricsEntry* e = entry_near(m, target_slip_m);
    if (!e) throw std::invalid_argument("no entry of metrics.json has horizon profiles (snapshot entries have them)");
    TrishearFit f;
    f.target_slip_m = target_slip_m;
    f.slip_m = e->slip_m;
    for (const HorizonRecord& h : e->horizons) {
        if (h.package != 0 || !h.profile) continue;  // pregrowth only: the growth strata were never flat at slip 0
        TrishearPoints pts = profile_points(*h.profile, s.max_points_per_horizon);
        if (pts.size() < 3) continue;
        f.layers.push_back(h.layer);
        f.dem.push_back(std::move(pts));
    }
    if (f.dem.size() < 2)
        throw std::invalid_argument("fewer than 2 pregrowth horizons with 3 valid bins at slip " +
                                    std::to_string(e->slip_m) + " m");
    if (!(e->slip_m > 0)) throw std::invalid_argument("the entry nearest the target slip has no slip");
    f.options = trishear_options_for(m.summary.geometry, e->slip_m, s);
    f.result = invert_trishear(f.dem, f.options);
    const TrishearParams& best = f.result.best;
    for (const TrishearPoints& h : f.dem) {
        TrishearPoints r = h;
        trishear_backward(best, r, 1.0);
        TrishearPoints line = line_through(r, r);
        trishear_forward(best, line, 1.0);
        f.restored.push_back(std::move(r));
        f.modelled.push_back(std::move(line));
    }
    // the zone at the end: from the final tip, the fault line's up-dip direction turned by psi_hw towards the
    // hanging wall and by psi_fw towards the footwall, to the top of the section
    const Eigen::Vector2d tip = f.result.best_final_tip, u = trishear_up_dip(best.dip_deg),
                          n = trishear_hw_normal(best.dip_deg);
    const double psi_hw = best.apical_deg * best.hw_fraction * M_PI / 180,
                 psi_fw = best.apical_deg * (1 - best.hw_fraction) * M_PI / 180;
    const Eigen::Vector2d edges[2] = {u * std::cos(psi_hw) + n * std::sin(psi_hw),
                                      u * std::cos(psi_fw) - n * std::sin(psi_fw)};
    const double top = m.summary.geometry.height_m;
    for (int k = 0; k < 2; ++k) {
        const double t = edges[k].y() > 1e-9 ? std::max(0.0, (top - tip.y()) / edges[k].y()) : top;
        f.zone_edges[std::size_t(k)] = tip + t * edges[k];
    }
    return f;
}

nlohmann::json trishear_fit_json(const TrishearFit& f)
{
    const TrishearInversionResult& r = f.result;
    const TrishearParams& b = r.best;
    const TrishearInversionOptions& o = f.options;
    nlohmann::json j;
    j[key::target_slip] = f.target_slip_m;
    j[key::slip] = f.slip_m;
    j[key::layers] = f.layers;
    j[key::best] = {{key::tip_x, b.tip_x},
                    {key::tip_y, b.tip_y},
                    {key::final_tip_x, r.best_final_tip.x()},
                    {key::final_tip_y, r.best_final_tip.y()},
                    {key::dip, b.dip_deg},
                    {key::apical, b.apical_deg},
                    {key::hw_fraction, b.hw_fraction},
                    {key::ps, b.ps},
                    {key::slip, b.slip},
                    {key::exponent, b.exponent}};
    j[key::misfit] = r.misfit;
    j[key::evaluations] = r.evaluations;
    j[key::spread] = {{key::threshold, r.spread_threshold},
                      {key::samples, r.spread_samples},
                      {key::final_tip_x, range_json(r.tip_x)},
                      {key::final_tip_y, range_json(r.tip_y)},
                      {key::dip, range_json(r.dip_deg)},
                      {key::apical, range_json(r.apical_deg)},
                      {key::ps, range_json(r.ps)},
                      {key::slip, range_json(r.slip)}};
    j[key::search] = {{key::step, o.step_m},
                      {key::tip_x, {o.tip_x.min, o.tip_x.max}},
                      {key::tip_y, {o.tip_y.min, o.tip_y.max}},
                      {key::dip, {o.dip_deg.min, o.dip_deg.max}},
                      {key::apical, {o.apical_deg.min, o.apical_deg.max}},
                      {key::ps, {o.ps.min, o.ps.max}},
                      {key::slip, {o.slip.min, o.slip.max}}};
    j[key::zone_edges] = {points_json({r.best_final_tip, f.zone_edges[0]}),
                          points_json({r.best_final_tip, f.zone_edges[1]})};
    nlohmann::json hs = nlohmann::json::array();
    for (std::size_t i = 0; i < f.dem.size(); ++i)
        hs.push_back({{key::layer, f.layers[i]},
                      {key::dem, points_json(f.dem[i])},
                      {key::restored, points_json(f.restored[i])},
                      {key::modelled, points_json(f.modelled[i])}});
    j[key::horizons] = hs;
    return j;
}

nlohmann::json trishear_document(const std::string& run_dir, bool fix_dip, const std::vector<TrishearFit>& fits)
{
    nlohmann::json doc;
    doc[key::format] = key::format_name;
    doc[key::run_dir] = run_dir;
    doc[key::fix_dip] = fix_dip;
    doc[key::fits] = nlohmann::json::array();
    for (const TrishearFit& f : fits) doc[key::fits].push_back(trishear_fit_json(f));
    return doc;
}

const std::vector<double>& default_trishear_slips()
{
    static const std::vector<double> slips{250.0, 500.0, 750.0};
    return slips;
}

TrishearTargets plan_trishear_targets(const RunMetrics& m, const std::vector<double>& targets)
{
    TrishearTargets t;
    for (const MetricsEntry& e : m.entries)
        if (has_profiles(e)) t.last_snapshot_slip_m = e.slip_m;  // entries are in order of slip
    // the entry of each fitted target
    std::vector<const MetricsEntry*> used;
    for (const double target : targets) {
        const MetricsEntry* e = entry_near(m, target);
        if (!e) {
            t.notes.push_back("target " + slip_text(target) + ": no entry has horizon profiles: skipped");
            continue;
        }
        if (target > t.last_snapshot_slip_m + trishear_target_reach_m) {
            t.notes.push_back("target " + slip_text(target) + " is beyond the run: its last snapshot entry is at " +
                              slip_text(t.last_snapshot_slip_m) + " of slip, more than " +
                              slip_text(trishear_target_reach_m) + " short of it: skipped");
            continue;
        }
        if (!(e->slip_m > 0)) {
            t.notes.push_back("target " + slip_text(target) + ": the snapshot entry nearest it has no slip: skipped");
            continue;
        }
        bool merged = false;
        for (std::size_t k = 0; k < used.size() && !merged; ++k)
            if (used[k] == e) {
                t.notes.push_back("target " + slip_text(target) + " maps to the same snapshot entry (slip " +
                                  slip_text(e->slip_m) + ") as target " + slip_text(t.fitted[k]) + ": fitted once");
                merged = true;
            }
        if (merged) continue;
        used.push_back(e);
        t.fitted.push_back(target);
    }
    return t;
}

TrishearRunResult fit_run_trishear(const TrishearRunRequest& r)
{
    std::error_code ec;
    if (!fs::is_directory(r.run_dir, ec)) throw TrishearInputError("run directory '" + r.run_dir + "' does not exist");
    const fs::path metrics_path = fs::path(r.run_dir) / metrics_file_name;
    if (!fs::is_regular_file(metrics_path, ec))
        throw TrishearInputError(metrics_path.string() + " does not exist: run `stratadem analyse " + r.run_dir +
                                 "` first");
    if (r.at_slip_m.empty()) throw TrishearInputError("no target slip (at least one, m)");
    for (const double s : r.at_slip_m)
        if (!(s > 0)) throw TrishearInputError("every target slip must be a number of m > 0");
    if (!(r.settings.step_m > 0 && r.settings.step_m <= 100))
        throw TrishearInputError("the restoration step must be in (0, 100] m of slip");
    RunMetrics metrics;
    try {
        metrics = read_metrics_file(metrics_path.string());
    } catch (const std::exception& e) {
        throw TrishearInputError(metrics_path.string() + ": " + e.what());
    }
    const TrishearTargets plan = plan_trishear_targets(metrics, r.at_slip_m);
    if (r.note)
        for (const std::string& n : plan.notes) r.note(n);
    if (plan.fitted.empty()) {
        std::string asked;
        for (const double s : r.at_slip_m) asked += (asked.empty() ? "" : ", ") + slip_text(s);
        throw TrishearInputError(
            std::isfinite(plan.last_snapshot_slip_m)
                ? metrics_path.string() + ": no target slip to fit (asked: " + asked +
                      "): the run's last snapshot entry is at " + slip_text(plan.last_snapshot_slip_m) +
                      " of slip, and a target may lie at most " + slip_text(trishear_target_reach_m) + " beyond it"
                : metrics_path.string() + ": no entry has horizon profiles (snapshot entries have them)");
    }
    TrishearRunResult out;
    for (const double target : plan.fitted) {
        const auto t0 = std::chrono::steady_clock::now();
        try {
            out.fits.push_back(fit_trishear(metrics, target, r.settings));
        } catch (const std::invalid_argument& e) {
            throw TrishearInputError(metrics_path.string() + ": " + e.what());
        }
        if (r.fitted)
            r.fitted(out.fits.back(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    const fs::path dir = r.out_dir.empty() ? fs::path(r.run_dir) : fs::path(r.out_dir);
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
    out.path = (dir / trishear_file_name).string();
    const nlohmann::json doc =
        trishear_document(fs::absolute(r.run_dir).lexically_normal().string(), r.settings.fix_dip, out.fits);
    write_file_atomically(out.path, doc.dump(1) + "\n");
    return out;
}

std::vector<TrishearFitSummary> trishear_summaries_from_json(const nlohmann::json& j)
{
    if (!j.is_object() || j.value(key::format, std::string()) != key::format_name)
        throw std::invalid_argument(std::string("not a trishear file: no \"") + key::format + "\": \"" +
                                    key::format_name + "\"");
    const auto fits = j.find(key::fits);
    if (fits == j.end() || !fits->is_array())
        throw std::invalid_argument(std::string("not a trishear file: no array \"") + key::fits + "\"");
    std::vector<TrishearFitSummary> out;
    for (const nlohmann::json& f : *fits) {
        const nlohmann::json& best = member(f, key::best);
        const nlohmann::json& spread = member(f, key::spread);
        TrishearFitSummary s;
        s.target_slip_m = number(f, key::target_slip);
        s.slip_m = number(f, key::slip);
        s.misfit_m = number(f, key::misfit);
        s.ps = number(best, key::ps);
        s.apical_deg = number(best, key::apical);
        s.dip_deg = number(best, key::dip);
        s.trishear_slip_m = number(best, key::slip);
        s.ps_spread = range_of(spread, key::ps);
        s.apical_spread = range_of(spread, key::apical);
        s.dip_spread = range_of(spread, key::dip);
        out.push_back(s);
    }
    return out;
}

std::vector<TrishearFitSummary> read_trishear_file(const std::string& path)
{
    return trishear_summaries_from_json(nlohmann::json::parse(read_text_file(path)));
}

}  // namespace stratadem
