//! \file metrics.cpp  Dips, fold zones, widths, breaching, growth thickness and particle strain.
#include "repro/metrics.hpp"

#include "core/geometry/cell_key.hpp"

#include "repro/fault_band.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

bool finite(double v)
{
    return std::isfinite(v);
}

//! Linear-interpolation percentile (as numpy's default) of the finite values; NaN if none.
double percentile(std::vector<double> v, double q)
{
    v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !finite(a); }), v.end());
    if (v.empty()) return metrics_nan;
    std::sort(v.begin(), v.end());
    const double pos = q / 100.0 * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

//! Bins i, i-h, i+h usable for a centred difference of `hz`.
bool centred_ok(const Horizon& hz, int i, int h)
{
    const int n = static_cast<int>(hz.size());
    if (i - h < 0 || i + h >= n) return false;
    if (!hz.valid(i - h) || !hz.valid(i + h)) return false;
    if (hz.offset && (hz.side(i - h) != hz.side(i) || hz.side(i + h) != hz.side(i))) return false;
    return true;
}

bool in_far_field(const Horizon& h, int i, double far)
{
    return h.x[i] <= h.x.front() + far || h.x[i] >= h.x.back() - far;
}

//! Runs of `flag` bins, bridging gaps of <= bridge bins, never across the split of an offset horizon.
std::vector<std::pair<int, int>> runs_of(const Horizon& h, const std::vector<char>& flag, int bridge)
{
    std::vector<std::pair<int, int>> runs;
    const int n = static_cast<int>(flag.size());
    for (int i = 0; i < n; ++i) {
        if (!flag[i]) continue;
        if (!runs.empty()) {
            auto& last = runs.back();
            const bool same_side = !h.offset || h.side(last.second) == h.side(i);
            if (i - last.second - 1 <= bridge && same_side) {
                last.second = i;
                continue;
            }
        }
        runs.push_back({i, i});
    }
    return runs;
}

Zone zone_of(const Horizon& h, int first, int last)
{
    Zone z;
    if (first < 0 || last < first) return z;
    z.first = first;
    z.last = last;
    z.x0 = h.x[first] - 0.5 * h.bin_width;
    z.x1 = h.x[last] + 0.5 * h.bin_width;
    return z;
}

//! The run on each side of the fault of an offset horizon that touches it (or {-1, -1}).
std::pair<std::pair<int, int>, std::pair<int, int>>
runs_at_fault(const Horizon& h, const std::vector<std::pair<int, int>>& runs, int reach)
{
    std::pair<int, int> fw{-1, -1}, hw{-1, -1};
    for (const auto& r : runs) {
        if (r.second < h.split && r.second >= h.split - 1 - reach) fw = r;
        if (r.first >= h.split && r.first <= h.split + reach && hw.first < 0) hw = r;
    }
    return {fw, hw};
}

double regional_dip(const Horizon& h, const std::vector<double>& dip, double far)
{
    std::vector<double> v;
    for (int i = 0; i < static_cast<int>(dip.size()); ++i)
        if (finite(dip[i]) && in_far_field(h, i, far)) v.push_back(dip[i]);
    const double r = median_of(v);
    return finite(r) ? r : 0.0;  // no far-field dip: flat regional
}

}  // namespace

std::vector<double> horizon_dips_deg(const Horizon& hz, int half_bins)
{
    const int n = static_cast<int>(hz.size());
    const int h = std::max(1, half_bins);
    std::vector<double> out(hz.size(), metrics_nan);
    for (int i = 0; i < n; ++i)
        if (centred_ok(hz, i, h)) out[i] = std::atan((hz.z[i + h] - hz.z[i - h]) / (hz.x[i + h] - hz.x[i - h])) * kDeg;
    return out;
}

std::vector<double> horizon_curvature(const Horizon& hz, int half_bins)
{
    const int n = static_cast<int>(hz.size());
    const int h = std::max(1, half_bins);
    std::vector<double> out(hz.size(), metrics_nan);
    for (int i = 0; i < n; ++i) {
        if (!centred_ok(hz, i, h) || !hz.valid(i)) continue;
        const double a = hz.x[i] - hz.x[i - h], b = hz.x[i + h] - hz.x[i];
        const double d1 = (hz.z[i + h] - hz.z[i - h]) / (a + b);
        const double d2 = 2.0 * ((hz.z[i + h] - hz.z[i]) / b - (hz.z[i] - hz.z[i - h]) / a) / (a + b);
        out[i] = d2 / std::pow(1.0 + d1 * d1, 1.5);
    }
    return out;
}

Zone monocline_zone(const Horizon& h, const std::vector<double>& dip, double regional, double threshold,
                    const MetricOptions& o)
{
    const int n = static_cast<int>(h.size());
    std::vector<char> above(h.size(), 0);
    int arg = -1;
    double best = -1;
    for (int i = 0; i < n; ++i) {
        if (!finite(dip[i])) continue;
        const double d = std::fabs(dip[i] - regional);
        above[i] = d > threshold;
        if (!in_far_field(h, i, o.far_field) && d > best) best = d, arg = i;
    }
    const auto runs = runs_of(h, above, o.bridge_bins);
    if (h.offset) {
        const int reach = std::max(1, o.dip_half_bins) + o.bridge_bins;
        const auto [fw, hw] = runs_at_fault(h, runs, reach);
        if (fw.first >= 0 || hw.first >= 0)
            return zone_of(h, fw.first >= 0 ? fw.first : hw.first, hw.first >= 0 ? hw.second : fw.second);
    }
    if (arg < 0 || !above[arg]) return {};
    for (const auto& r : runs)
        if (r.first <= arg && arg <= r.second) return zone_of(h, r.first, r.second);
    return {};
}

double tanh_zone_width(double amplitude, double w, double slope, double threshold_deg)
{
    if (!finite(amplitude) || !(w > 0) || !finite(slope)) return metrics_nan;
    const double k = amplitude / (2.0 * w), t = threshold_deg / kDeg, base = std::atan(slope);
    auto dev = [&](double u) {
        const double c = std::cosh(u);
        return std::fabs(std::atan(slope - k / (c * c)) - base);
    };
    if (!(dev(0.0) > t)) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (dev(hi) > t && hi < 50.0) hi *= 2.0;
    for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (dev(mid) > t ? lo : hi) = mid;
    }
    return 2.0 * w * 0.5 * (lo + hi);
}

TanhFit fit_tanh_monocline(const Horizon& h, const MetricOptions& o)
{
    TanhFit f;
    std::vector<double> xs, zs;
    for (std::size_t i = 0; i < h.size(); ++i)
        if (h.valid(i)) xs.push_back(h.x[i]), zs.push_back(h.z[i]);
    const int n = static_cast<int>(xs.size());
    if (n < 6 || h.size() < 2) return f;
    const double xmid = 0.5 * (h.x.front() + h.x.back());
    const double lo_c = h.x.front() + o.far_field, hi_c = h.x.back() - o.far_field;
    const double bw = h.bin_width > 0 ? h.bin_width : (h.x.back() - h.x.front()) / (h.size() - 1);
    struct Best {
        double sse = std::numeric_limits<double>::infinity(), xc = 0, w = 0;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
    } best;
    // sse of the best (a, b, A) for given (x_c, w), over every stride-th valid bin
    auto eval = [&](double xc, double w, int stride) {
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero();
        for (int i = 0; i < n; i += stride) {
            const Eigen::Vector3d r(1.0, xs[i] - xmid, std::tanh((xs[i] - xc) / w));
            ata += r * r.transpose();
            atb += r * zs[i];
        }
        const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
        if (ldlt.info() != Eigen::Success) return;
        const Eigen::Vector3d c = ldlt.solve(atb);
        double sse = 0;
        for (int i = 0; i < n; i += stride) {
            const double e = zs[i] - (c[0] + c[1] * (xs[i] - xmid) + c[2] * std::tanh((xs[i] - xc) / w));
            sse += e * e;
        }
        if (finite(sse) && sse < best.sse) best.sse = sse, best.xc = xc, best.w = w, best.c = c;
    };
    // coarse grid (on at most ~120 bins, x_c every max(w, fold zone / 80)), then a fine grid on all bins
    const double w_lo = 0.5 * bw, w_hi = 3000.0;
    const int nw = 40, stride = std::max(1, n / 120);
    const double xc_step = std::max(bw, (hi_c - lo_c) / 80.0);
    for (double xc = std::max(lo_c, h.x.front()); xc <= std::min(hi_c, h.x.back()) + 1e-9; xc += xc_step)
        for (int k = 0; k < nw; ++k) eval(xc, w_lo * std::pow(w_hi / w_lo, k / (nw - 1.0)), stride);
    if (!finite(best.sse)) return f;
    const double xc0 = best.xc, w0 = best.w, step = std::pow(w_hi / w_lo, 1.0 / (nw - 1.0));
    best.sse = std::numeric_limits<double>::infinity();
    for (int a = -10; a <= 10; ++a)
        for (int k = -10; k <= 10; ++k) eval(xc0 + a * 0.1 * xc_step, w0 * std::pow(step, k / 10.0), 1);
    if (!finite(best.sse)) return f;
    f.ok = true;
    f.x_c = best.xc;
    f.w = best.w;
    f.slope = best.c[1];
    f.amplitude = -2.0 * best.c[2];
    f.rms = std::sqrt(best.sse / n);
    f.limb_dip_deg = std::fabs(std::atan(f.slope - f.amplitude / (2.0 * f.w)) - std::atan(f.slope)) * kDeg;
    f.width_m = tanh_zone_width(f.amplitude, f.w, f.slope, o.threshold_deg);
    f.widths.push_back({o.threshold_deg, f.width_m});
    for (const double t : o.sensitivity_deg) f.widths.push_back({t, tanh_zone_width(f.amplitude, f.w, f.slope, t)});
    // a monocline, not noise or a section-wide tilt: down towards the hanging wall by clearly more than the
    // residual and one element, and its width scale 2 w inside the fold zone (between the far fields)
    f.significant = n >= 8 && f.amplitude > std::max(3.0 * f.rms, bw) && 2.0 * f.w < hi_c - lo_c;
    return f;
}

HorizonMetrics horizon_metrics(const Horizon& h, const MetricOptions& o)
{
    HorizonMetrics m;
    m.layer = h.layer;
    m.package = h.package;
    m.z_ref = h.z_ref;
    m.offset = h.offset;
    m.jump_m = h.jump;
    m.split_x = h.split_x;
    m.dip_deg = horizon_dips_deg(h, o.dip_half_bins);
    m.curvature = horizon_curvature(h, o.dip_half_bins);
    const int n = static_cast<int>(h.size());
    if (n == 0) return m;
    m.regional_dip_deg = regional_dip(h, m.dip_deg, o.far_field);

    std::vector<double> dev;
    double best = -1;
    for (int i = 0; i < n; ++i) {
        if (!finite(m.dip_deg[i]) || in_far_field(h, i, o.far_field)) continue;
        const double d = std::fabs(m.dip_deg[i] - m.regional_dip_deg);
        dev.push_back(d);
        if (d > best) best = d, m.limb_x = h.x[i];
    }
    if (!dev.empty()) {
        m.limb_dip_max_deg = best;
        m.limb_dip_p95_deg = percentile(dev, 95.0);
    }

    m.monocline = monocline_zone(h, m.dip_deg, m.regional_dip_deg, o.threshold_deg, o);
    m.width_m = m.monocline.width();
    if (!m.monocline.empty()) {
        double sum = 0;
        int k = 0;
        for (int i = m.monocline.first; i <= m.monocline.last; ++i)
            if (finite(m.dip_deg[i])) sum += std::fabs(m.dip_deg[i] - m.regional_dip_deg), ++k;
        if (k) m.limb_dip_mean_deg = sum / k;
    }
    m.widths.push_back({o.threshold_deg, m.width_m});
    for (const double t : o.sensitivity_deg)
        m.widths.push_back({t, monocline_zone(h, m.dip_deg, m.regional_dip_deg, t, o).width()});

    if (!h.offset) m.fit = fit_tanh_monocline(h, o);
    if (h.offset) {
        m.throw_m = h.z_fault_fw - h.z_fault_hw;
        // syncline (HW) and anticline (FW) at the fault: bins dipping towards the hanging wall by more than
        // θ_t, contiguous with the fault, with the right mean curvature sign; measured from the fault trace
        std::vector<char> down(h.size(), 0);
        for (int i = 0; i < n; ++i)
            down[i] = finite(m.dip_deg[i]) && m.dip_deg[i] - m.regional_dip_deg < -o.threshold_deg;
        const auto runs = runs_of(h, down, o.bridge_bins);
        const int reach = std::max(1, o.dip_half_bins) + o.bridge_bins;
        const auto [fw, hw] = runs_at_fault(h, runs, reach);
        auto mean_curv = [&](std::pair<int, int> r) {
            double s = 0;
            int k = 0;
            for (int i = r.first; i <= r.second; ++i)
                if (finite(m.curvature[i])) s += m.curvature[i], ++k;
            return k ? s / k : 0.0;
        };
        m.syncline_width_m = 0.0;
        m.anticline_width_m = 0.0;
        if (hw.first >= 0 && mean_curv(hw) > 0)
            m.syncline_width_m = std::max(0.0, h.x[hw.second] + 0.5 * h.bin_width - h.split_x);
        if (fw.first >= 0 && mean_curv(fw) < 0)
            m.anticline_width_m = std::max(0.0, h.split_x - (h.x[fw.first] - 0.5 * h.bin_width));
    }
    return m;
}

double hw_fault_dip_deg(const Horizon& h, const HorizonMetrics& m, double fault_x, double reach)
{
    if (!finite(fault_x) || !finite(m.regional_dip_deg)) return metrics_nan;
    double sum = 0;
    int k = 0;
    for (std::size_t i = 0; i < h.size() && i < m.dip_deg.size(); ++i)
        if (h.x[i] > fault_x && h.x[i] <= fault_x + reach && finite(m.dip_deg[i]))
            sum += m.regional_dip_deg - m.dip_deg[i], ++k;  // the HW is at +x: rising to the fault = θ < θ_r
    return k ? sum / k : metrics_nan;
}

LineFit fit_line(const std::vector<double>& xs_in, const std::vector<double>& ys_in)
{
    LineFit f;
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < xs_in.size() && i < ys_in.size(); ++i)
        if (finite(xs_in[i]) && finite(ys_in[i])) xs.push_back(xs_in[i]), ys.push_back(ys_in[i]);
    f.n = static_cast<int>(xs.size());
    if (f.n < 2) return f;
    const double mx = std::accumulate(xs.begin(), xs.end(), 0.0) / f.n;
    const double my = std::accumulate(ys.begin(), ys.end(), 0.0) / f.n;
    double sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < f.n; ++i) {
        sxx += (xs[i] - mx) * (xs[i] - mx);
        sxy += (xs[i] - mx) * (ys[i] - my);
        syy += (ys[i] - my) * (ys[i] - my);
    }
    if (!(sxx > 0)) return f;
    f.slope = sxy / sxx;
    f.intercept = my - f.slope * mx;
    f.r = syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
    return f;
}

WideningFit fit_widening(const std::vector<double>& heights, const std::vector<double>& widths)
{
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < heights.size() && i < widths.size(); ++i)
        if (finite(heights[i]) && finite(widths[i]) && widths[i] > 0) xs.push_back(heights[i]), ys.push_back(widths[i]);
    const LineFit l = fit_line(xs, ys);
    WideningFit f;
    f.n = l.n;
    f.slope = l.slope;
    f.intercept = l.intercept;
    f.r = l.r;
    f.widens_upward = f.n >= 3 && finite(f.slope) && f.slope > 0;
    return f;
}

GrowthMetrics growth_metrics(int package, const Horizon& base, const Horizon& top, const MetricOptions& o,
                             double pregrowth_fault_x)
{
    if (base.size() != top.size()) throw std::invalid_argument("growth_metrics: surfaces on different bin grids");
    GrowthMetrics g;
    g.package = package;
    g.fault_x = finite(base.split_x) ? base.split_x : top.split_x;
    // the largest jump of a package surface can be the edge of a patch of thin footwall growth, far from the
    // fault (an unbreached fold's crest collects growth only in patches): then the pregrowth's trace is used
    if (base.offset && finite(pregrowth_fault_x) &&
        !(std::fabs(g.fault_x - pregrowth_fault_x) <= o.growth_fault_reach)) {
        g.fault_x = pregrowth_fault_x;
        g.fault_from_pregrowth = true;
    }
    const int n = static_cast<int>(base.size());
    g.thickness.assign(base.size(), metrics_nan);
    std::vector<double> ff, fold, hw, fw;
    for (int i = 0; i < n; ++i) {
        if (!base.valid(i) || !top.valid(i)) continue;
        const double t = std::max(0.0, top.z[i] - base.z[i]);
        g.thickness[i] = t;
        const double d = base.x[i] - g.fault_x;
        if (d > o.growth_far_field) ff.push_back(t);
        if (d > 0 && d <= o.growth_window) fold.push_back(t);
        if (d > 0 && d <= o.growth_window) hw.push_back(t);
        if (d < 0 && d >= -o.growth_window) fw.push_back(t);
    }
    g.t_ff = median_of(ff);
    if (!fold.empty()) {
        g.t_min = *std::min_element(fold.begin(), fold.end());
        g.t_max = *std::max_element(fold.begin(), fold.end());
    }
    if (g.t_ff > 0) g.t_min_ratio = g.t_min / g.t_ff, g.t_max_ratio = g.t_max / g.t_ff;
    g.t_hw = median_of(hw);
    g.t_fw = median_of(fw);
    if (g.t_fw > 0) g.expansion_index = g.t_hw / g.t_fw;
    return g;
}

// ---- strain -----------------------------------------------------------------------------------------

StrainMeasures strain_measures(double e11, double e12, double e21, double e22)
{
    StrainMeasures s;
    const double f11 = 1 + e11, f12 = e12, f21 = e21, f22 = 1 + e22;
    // C = Fᵀ F
    const double c11 = f11 * f11 + f21 * f21, c12 = f11 * f12 + f21 * f22, c22 = f12 * f12 + f22 * f22;
    const double half_tr = 0.5 * (c11 + c22);
    const double disc = std::sqrt(std::max(0.0, 0.25 * (c11 - c22) * (c11 - c22) + c12 * c12));
    s.lambda1 = half_tr + disc;
    s.lambda2 = half_tr - disc;
    const double det_f = f11 * f22 - f12 * f21;
    s.e1 = std::sqrt(std::max(0.0, s.lambda1)) - 1;
    s.e2 = std::sqrt(std::max(0.0, s.lambda2)) - 1;
    s.dilatation = det_f - 1;              // = (1 + e1)(1 + e2) - 1 for det F > 0
    const double prod = std::fabs(det_f);  // √(λ1 λ2) = |det F|, exact even where λ2 underflows
    s.gamma_max = prod > 0 ? (s.lambda1 - s.lambda2) / (2.0 * prod) : metrics_nan;
    s.rotation_deg = std::atan2(f21 - f12, f11 + f22) * kDeg;
    return s;
}

bool fit_displacement_gradient(const std::vector<double>& X, const std::vector<double>& Y,
                               const std::vector<double>& ux, const std::vector<double>& uy, double e[4], double t[2])
{
    const int n = static_cast<int>(X.size());
    if (n < 3 || Y.size() != X.size() || ux.size() != X.size() || uy.size() != X.size()) return false;
    double cx = 0, cy = 0;
    for (int i = 0; i < n; ++i) cx += X[i], cy += Y[i];
    cx /= n, cy /= n;
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max({scale, std::fabs(X[i] - cx), std::fabs(Y[i] - cy)});
    if (!(scale > 0)) return false;
    Eigen::MatrixXd A(n, 3);
    Eigen::MatrixXd b(n, 2);
    for (int i = 0; i < n; ++i) {
        A(i, 0) = 1.0;
        A(i, 1) = (X[i] - cx) / scale;  // scaled for conditioning
        A(i, 2) = (Y[i] - cy) / scale;
        b(i, 0) = ux[i];
        b(i, 1) = uy[i];
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-8);
    if (qr.rank() < 3) return false;
    const Eigen::MatrixXd sol = qr.solve(b);
    e[0] = sol(1, 0) / scale;
    e[1] = sol(2, 0) / scale;
    e[2] = sol(1, 1) / scale;
    e[3] = sol(2, 1) / scale;
    // translation at the centroid -> at the origin of X
    t[0] = sol(0, 0) - e[0] * cx - e[1] * cy;
    t[1] = sol(0, 1) - e[2] * cx - e[3] * cy;
    return true;
}

StrainField particle_strain(const Frame& from, const Frame& to, const StrainOptions& o)
{
    for (const Frame* f : {&from, &to})
        for (const std::size_t m : {f->y.size(), f->radius.size(), f->body.size(), f->id.size()})
            if (m != f->x.size()) throw std::invalid_argument("particle_strain: per-particle vectors differ in length");
    std::unordered_map<std::int64_t, std::size_t> later;
    later.reserve(to.id.size());
    for (std::size_t i = 0; i < to.id.size(); ++i)
        if (to.body[i] < 0) later.emplace(to.id[i], i);
    StrainField s;
    double rsum = 0;
    for (std::size_t i = 0; i < from.id.size(); ++i) {
        if (from.body[i] >= 0) continue;
        const auto it = later.find(from.id[i]);
        if (it == later.end()) continue;
        s.id.push_back(from.id[i]);
        s.x0.push_back(from.x[i]);
        s.y0.push_back(from.y[i]);
        s.x.push_back(to.x[it->second]);
        s.y.push_back(to.y[it->second]);
        s.r.push_back(from.radius[i]);
        rsum += from.radius[i];
    }
    const int n = static_cast<int>(s.id.size());
    s.gamma.assign(n, metrics_nan);
    s.dilatation.assign(n, metrics_nan);
    s.neighbours.assign(n, 0);
    if (n == 0) return s;
    s.radius = o.radius > 0 ? o.radius : 4.0 * rsum / n;
    const double cell = s.radius;
    std::unordered_map<long long, std::vector<int>> cells;
    auto key = [](long long cx, long long cy) { return cell_key(cx, cy); };
    std::vector<long long> cx(n), cy(n);
    for (int a = 0; a < n; ++a) {
        cx[a] = static_cast<long long>(std::floor(s.x0[a] / cell));
        cy[a] = static_cast<long long>(std::floor(s.y0[a] / cell));
        cells[key(cx[a], cy[a])].push_back(a);
    }
    std::vector<double> X, Y, ux, uy;
    for (int a = 0; a < n; ++a) {
        X.assign(1, s.x0[a]);
        Y.assign(1, s.y0[a]);
        ux.assign(1, s.x[a] - s.x0[a]);
        uy.assign(1, s.y[a] - s.y0[a]);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                const auto it = cells.find(key(cx[a] + dx, cy[a] + dy));
                if (it == cells.end()) continue;
                for (const int b : it->second) {
                    if (b == a) continue;
                    const double ddx = s.x0[b] - s.x0[a], ddy = s.y0[b] - s.y0[a];
                    if (ddx * ddx + ddy * ddy > s.radius * s.radius) continue;
                    X.push_back(s.x0[b]);
                    Y.push_back(s.y0[b]);
                    ux.push_back(s.x[b] - s.x0[b]);
                    uy.push_back(s.y[b] - s.y0[b]);
                }
            }
        s.neighbours[a] = static_cast<int>(X.size()) - 1;
        if (s.neighbours[a] < o.min_neighbours) continue;
        double e[4], t[2];
        if (!fit_displacement_gradient(X, Y, ux, uy, e, t)) continue;
        const StrainMeasures m = strain_measures(e[0], e[1], e[2], e[3]);
        s.gamma[a] = m.gamma_max;
        s.dilatation[a] = m.dilatation;
    }
    return s;
}

StrainTip strain_fault_tip(const StrainField& f, const FaultTrace& fault, double gamma_min, double median_factor)
{
    StrainTip tip;
    const int n = static_cast<int>(f.id.size());
    if (n == 0) return tip;
    tip.threshold = std::max(gamma_min, median_factor * median_of(f.gamma));
    if (!finite(tip.threshold)) tip.threshold = gamma_min;
    std::vector<int> members;
    double rsum = 0;
    for (int a = 0; a < n; ++a) {
        rsum += f.r[a];
        if (finite(f.gamma[a]) && f.gamma[a] > tip.threshold) members.push_back(a);
    }
    if (members.empty()) return tip;
    const double near = 4.0 * rsum / n;
    const double link = f.radius > 0 ? f.radius : near;  // the fit radius
    const std::vector<char> in_band = fault_band(f.x, f.y, members, link, near, fault);
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < members.size(); ++k) {
        if (!in_band[k]) continue;
        const int a = members[k];
        ++tip.band_size;
        if (f.y[a] + f.r[a] > best) best = f.y[a] + f.r[a], tip.x = f.x[a];
    }
    if (tip.band_size > 0) {
        tip.found = true;
        tip.y = best;
    }
    return tip;
}

// ---- one frame --------------------------------------------------------------------------------------

FrameMetrics frame_metrics(const Frame& frame, const FaultTrace& fault, const HorizonOptions& ho,
                           const MetricOptions& o)
{
    FrameMetrics fm;
    fm.slip = frame.slip;
    fm.horizons = extract_horizons(frame, fault, ho);
    fm.metrics.reserve(fm.horizons.size());
    for (const Horizon& h : fm.horizons) fm.metrics.push_back(horizon_metrics(h, o));

    int max_package = 0;
    double growth_ref = -std::numeric_limits<double>::infinity();
    std::vector<double> heights, widths, fit_heights, fit_widths;
    std::vector<int> pre;  // pregrowth horizons, ascending layer id (= ascending height)
    for (int k = 0; k < static_cast<int>(fm.horizons.size()); ++k) {
        const Horizon& h = fm.horizons[k];
        const HorizonMetrics& m = fm.metrics[k];
        max_package = std::max(max_package, h.package);
        if (h.package != 0) {
            if (h.jumped && h.z_ref > growth_ref) growth_ref = h.z_ref, fm.highest_offset_growth_layer = h.layer;
            continue;
        }
        pre.push_back(k);
        if (fm.top_pregrowth < 0 || h.layer > fm.horizons[fm.top_pregrowth].layer) fm.top_pregrowth = k;
        heights.push_back(h.z_ref);
        widths.push_back(m.width_m);
        if (m.fit.ok && m.fit.significant) fit_heights.push_back(h.z_ref), fit_widths.push_back(m.fit.width_m);
        if (!h.offset) continue;
        if (finite(m.syncline_width_m))
            fm.max_syncline_width_m = finite(fm.max_syncline_width_m)
                                          ? std::max(fm.max_syncline_width_m, m.syncline_width_m)
                                          : m.syncline_width_m;
        if (finite(m.anticline_width_m))
            fm.max_anticline_width_m = finite(fm.max_anticline_width_m)
                                           ? std::max(fm.max_anticline_width_m, m.anticline_width_m)
                                           : m.anticline_width_m;
    }
    auto fault_height = [&](const Horizon& h) { return h.z_ref; };
    bool contiguous = true;
    for (const int k : pre) {
        const Horizon& h = fm.horizons[k];
        if (!h.offset) {
            contiguous = false;
            continue;
        }
        fm.highest_offset_height = fault_height(h);
        fm.highest_offset_layer = h.layer;
        if (contiguous) fm.tip_height = fault_height(h), fm.tip_layer = h.layer;
    }
    if (fm.top_pregrowth >= 0) fm.top_pregrowth_offset = fm.horizons[fm.top_pregrowth].offset;
    BondBandResult bonds = broken_bond_band(frame, fm.horizons, fm.top_pregrowth, fault, o.bond_band_surface_depth);
    fm.bonds = std::move(bonds.layers);
    fm.bond_band = bonds.band;
    // bed dip at the fault: from the horizon's own cut when offset; a continuous growth horizon from the
    // fault trace at the top of the pregrowth (the fault line at its own height lies far in the footwall,
    // where the growth thins out), a continuous pregrowth one from the fault line at its height
    const double x_pre = fm.top_pregrowth >= 0 ? fm.horizons[fm.top_pregrowth].split_x : metrics_nan;
    for (std::size_t k = 0; k < fm.horizons.size(); ++k) {
        const Horizon& h = fm.horizons[k];
        const double fault_x = !h.offset && h.package > 0 ? x_pre : h.split_x;
        fm.metrics[k].hw_fault_dip_deg = hw_fault_dip_deg(h, fm.metrics[k], fault_x, o.fault_dip_reach);
    }
    fm.widening = fit_widening(heights, widths);
    fm.widening_fit = fit_widening(fit_heights, fit_widths);

    for (int p = 0; p <= max_package; ++p) fm.package_surfaces.push_back(package_surface(frame, p, fault, ho));
    for (int p = 1; p <= max_package; ++p)
        fm.growth.push_back(growth_metrics(p, fm.package_surfaces[p - 1], fm.package_surfaces[p], o, x_pre));
    return fm;
}

}  // namespace stratadem
