//! \file trishear_fit.cpp  Trishear fitted to a run's pregrowth horizons (trishear_fit.hpp).
#include "repro/trishear_fit.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace stratadem {
namespace {

//! The snapshot entry with horizon profiles nearest `target`, or nullptr.
const MetricsEntry* entry_near(const RunMetrics& m, double target)
{
    const MetricsEntry* best = nullptr;
    for (const MetricsEntry& e : m.entries) {
        bool profiles = false;
        for (const HorizonRecord& h : e.horizons) profiles = profiles || h.profile.has_value();
        if (!profiles) continue;
        if (!best || std::fabs(e.slip_m - target) < std::fabs(best->slip_m - target)) best = &e;
    }
    return best;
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
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    const Eigen::Vector2d dir = eig.eigenvectors().col(1);  // the larger eigenvalue: along the line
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
    nlohmann::json j;
    j["target_slip_m"] = f.target_slip_m;
    j["slip_m"] = f.slip_m;
    j["layers"] = f.layers;
    j["best"] = {{"tip_x_m", b.tip_x},
                 {"tip_y_m", b.tip_y},
                 {"final_tip_x_m", r.best_final_tip.x()},
                 {"final_tip_y_m", r.best_final_tip.y()},
                 {"dip_deg", b.dip_deg},
                 {"apical_deg", b.apical_deg},
                 {"hw_fraction", b.hw_fraction},
                 {"ps", b.ps},
                 {"slip_m", b.slip},
                 {"exponent", b.exponent}};
    j["misfit_m"] = r.misfit;
    j["evaluations"] = r.evaluations;
    j["spread"] = {{"threshold_m", r.spread_threshold},     {"samples", r.spread_samples},
                   {"final_tip_x_m", range_json(r.tip_x)}, {"final_tip_y_m", range_json(r.tip_y)},
                   {"dip_deg", range_json(r.dip_deg)},     {"apical_deg", range_json(r.apical_deg)},
                   {"ps", range_json(r.ps)},               {"slip_m", range_json(r.slip)}};
    j["search"] = {{"step_m", f.options.step_m},
                   {"tip_x_m", {f.options.tip_x.min, f.options.tip_x.max}},
                   {"tip_y_m", {f.options.tip_y.min, f.options.tip_y.max}},
                   {"dip_deg", {f.options.dip_deg.min, f.options.dip_deg.max}},
                   {"apical_deg", {f.options.apical_deg.min, f.options.apical_deg.max}},
                   {"ps", {f.options.ps.min, f.options.ps.max}},
                   {"slip_m", {f.options.slip.min, f.options.slip.max}}};
    j["zone_edges"] = {points_json({r.best_final_tip, f.zone_edges[0]}),
                       points_json({r.best_final_tip, f.zone_edges[1]})};
    nlohmann::json hs = nlohmann::json::array();
    for (std::size_t i = 0; i < f.dem.size(); ++i)
        hs.push_back({{"layer", f.layers[i]},
                      {"dem", points_json(f.dem[i])},
                      {"restored", points_json(f.restored[i])},
                      {"modelled", points_json(f.modelled[i])}});
    j["horizons"] = hs;
    return j;
}

}  // namespace stratadem
