#include "repro/trishear.hpp"

#include "repro/tls_line.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double radians(double deg)
{
    return deg * kPi / 180.0;
}

std::string number(double v)
{
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

[[noreturn]] void bad_param(const std::string& name, double value, const std::string& rule)
{
    throw std::invalid_argument("trishear: " + name + " = " + number(value) + " " + rule);
}

// ---- the velocity field ------------------------------------------------------------------------------
//
// Derivation (fault-tip frame, per unit slip, footwall fixed, hanging wall at (v0, 0)). In 2-D an
// incompressible field is v = (∂φ/∂y, −∂φ/∂x) for a stream function φ. Trishear fields depend on the
// direction from the tip only, so take φ homogeneous of degree 1: φ = x F(η), η = y / x (x > 0). Then
//     v_x = F'(η),   v_y = η F'(η) − F(η),
// which is divergence-free for any F (with F' continuous the field is continuous too). Outside the zone
// φ = v0 y in the hanging wall (v = (v0, 0)) and φ = 0 in the footwall. The zone is −m_fw <= η <= m_hw,
// m_hw = tan ψ_hw, m_fw = tan ψ_fw. Continuity of v at both boundaries (equivalently of φ and ∇φ) asks
//     F(−m_fw) = 0, F'(−m_fw) = 0   (footwall boundary: v = 0),
//     F(m_hw) = v0 m_hw, F'(m_hw) = v0   (hanging-wall boundary: v = (v0, 0), so v_y = m_hw v0 − F = 0).
// The first and third give the flux condition ∫ F' dη over the zone = v0 m_hw: the mean of v_x across the
// zone (in η) must be v0 m_hw / (m_hw + m_fw), v0 / 2 in the symmetric case. With ζ = η / m_hw on the
// hanging-wall side and ζ = η / m_fw on the footwall side (ζ in [−1, 1]) and the velocity exponent s:
//     v_x = v0 [β + (1 − β) ζ^{1/s}]           (ζ >= 0)
//     v_x = v0 β [1 − |ζ|^{1/s}]                (ζ < 0),
// continuous at ζ = 0 (v0 β), v0 at ζ = 1, 0 at ζ = −1. The flux condition fixes β = m_hw / (m_hw + m_fw)
// for every s (1/2 when symmetric). Integrating F' from the footwall boundary gives, on both sides,
//     v_y = v0 κ / (1 + s) [|ζ|^{(1+s)/s} − 1],   κ = m_hw m_fw / (m_hw + m_fw),
// which vanishes on both boundaries. Symmetric (m_hw = m_fw = m: β = 1/2, κ = m/2) this is Zehnder &
// Allmendinger's field: s = 1 their linear eq. 6, v_x = (v0/2)(y/(mx) + 1), v_y = (v0 m/4)[(y/(mx))² − 1],
// s = c their concentration-factor field (SCIENCE.md §7). The field is divergence-free for every s >= 1,
// area-preserving; asymmetric, v_x has a kink (s = 1) on the fault line ahead of the tip, and for s > 1 the
// gradient of v_x is infinite there (as in the symmetric field).
struct Field {
    double m_hw = 0, m_fw = 0;  // tan ψ_hw, tan ψ_fw
    double beta = 0.5;          // v_x / v0 on the fault line ahead of the tip
    double w_hw = 0, w_fw = 0;  // v0 (1 − β), v0 β: the ζ^{1/s} coefficients
    double v0beta = 0;          // v0 β
    double vy_amp = 0;          // v0 κ / (1 + s)
    double v0 = -1;
    double inv_s = 1;
    bool linear = true;
    double rho = 0;  // P/S
    Eigen::Vector2d u{0, 1}, n{1, 0};
};

Field make_field(const TrishearParams& p)
{
    Field f;
    f.m_hw = std::tan(radians(p.apical_deg * p.hw_fraction));
    f.m_fw = std::tan(radians(p.apical_deg * (1.0 - p.hw_fraction)));
    f.beta = f.m_hw / (f.m_hw + f.m_fw);
    f.v0 = p.normal ? -1.0 : 1.0;
    f.w_hw = f.v0 * (1.0 - f.beta);
    f.w_fw = f.v0 * f.beta;
    f.v0beta = f.v0 * f.beta;
    const double kappa = f.m_hw * f.m_fw / (f.m_hw + f.m_fw);
    f.vy_amp = f.v0 * kappa / (1.0 + p.exponent);
    f.inv_s = 1.0 / p.exponent;
    f.linear = p.exponent == 1.0;
    f.rho = p.ps;
    f.u = trishear_up_dip(p.dip_deg);
    f.n = trishear_hw_normal(p.dip_deg);
    return f;
}

// The zone's formula at x > 0, also evaluated a little outside the zone (|ζ| > 1) so that an RK4 step
// across an exit sees a smooth field; far outside (|ζ| > 1.5) it gives the rigid value.
inline Eigen::Vector2d zone_velocity(const Field& f, double x, double y)
{
    if (y >= 0) {
        const double z = y / (f.m_hw * x);
        if (z > 1.5) return {f.v0, 0.0};
        const double q = f.linear ? z : std::pow(z, f.inv_s);
        return {f.v0beta + f.w_hw * q, f.vy_amp * (z * q - 1.0)};
    }
    const double a = -y / (f.m_fw * x);
    if (a > 1.5) return {0.0, 0.0};
    const double q = f.linear ? a : std::pow(a, f.inv_s);
    return {f.v0beta - f.w_fw * q, f.vy_amp * (a * q - 1.0)};
}

enum class Region { footwall, hanging_wall, zone };

inline Region classify(const Field& f, double x, double y)
{
    if (x <= 0) return y >= 0 ? Region::hanging_wall : Region::footwall;
    if (y >= f.m_hw * x) return Region::hanging_wall;
    if (-y >= f.m_fw * x) return Region::footwall;
    return Region::zone;
}

inline Eigen::Vector2d field_velocity(const Field& f, double x, double y)
{
    switch (classify(f, x, y)) {
    case Region::hanging_wall:
        return {f.v0, 0.0};
    case Region::footwall:
        return {0.0, 0.0};
    case Region::zone:
        break;
    }
    return zone_velocity(f, x, y);
}

// > 0 outside the zone, < 0 inside, continuous (also across y = 0 and for x <= 0).
inline double outside(const Field& f, const Eigen::Vector2d& q)
{
    return q.y() >= 0 ? q.y() - f.m_hw * q.x() : -q.y() - f.m_fw * q.x();
}

// ---- integration in the moving tip frame ---------------------------------------------------------------
//
// Relative to the tip, which moves at σ ρ u per unit of the integration variable τ (τ = slip done, σ = +1
// forward; slip undone, σ = −1, backward), a point moves at w(q) = σ (v(q) − (ρ, 0)): an autonomous ODE.
// Outside the zone w is constant, (σ (v0 − ρ), 0) in the hanging wall and (−σ ρ, 0) in the footwall, so the
// rigid part of a path (and its entry into the zone, moving along x' at constant y') is exact.
struct Stepper {
    const Field& f;
    double sigma;

    Eigen::Vector2d w_zone(const Eigen::Vector2d& q) const
    {
        const Eigen::Vector2d v = q.x() > 0 ? zone_velocity(f, q.x(), q.y()) : field_velocity(f, q.x(), q.y());
        return {sigma * (v.x() - f.rho), sigma * v.y()};
    }
    Eigen::Vector2d w_piecewise(const Eigen::Vector2d& q) const
    {
        const Eigen::Vector2d v = field_velocity(f, q.x(), q.y());
        return {sigma * (v.x() - f.rho), sigma * v.y()};
    }
    template <class W> Eigen::Vector2d rk4(const Eigen::Vector2d& q, const Eigen::Vector2d& k1, double dt, W w) const
    {
        const Eigen::Vector2d k2 = w(Eigen::Vector2d(q + 0.5 * dt * k1));
        const Eigen::Vector2d k3 = w(Eigen::Vector2d(q + 0.5 * dt * k2));
        const Eigen::Vector2d k4 = w(Eigen::Vector2d(q + dt * k3));
        return q + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    Eigen::Vector2d zone_step(const Eigen::Vector2d& q, const Eigen::Vector2d& k1, double dt) const
    {
        return rk4(q, k1, dt, [this](const Eigen::Vector2d& p) { return w_zone(p); });
    }

    // The step from q (inside) over dt ends outside: the fraction θ of dt at which the RK4 path
    // q -> zone_step(q, θ dt) leaves the zone (Illinois false position, bisection when it stalls);
    // returns θ and the end point, on or just outside the boundary.
    std::pair<double, Eigen::Vector2d> exit(const Eigen::Vector2d& q, const Eigen::Vector2d& k1, double dt,
                                            const Eigen::Vector2d& q_out) const
    {
        double a = 0, ga = std::min(outside(f, q), 0.0), b = 1, gb = outside(f, q_out);
        Eigen::Vector2d pb = q_out;
        int last = 0;
        const double scale = 1e-13 * (1.0 + q.norm());
        for (int it = 0; it < 100 && b - a > 1e-14; ++it) {
            double t = (a * gb - b * ga) / (gb - ga);
            if (!(t > a + 1e-6 * (b - a) && t < b - 1e-6 * (b - a))) t = 0.5 * (a + b);
            const Eigen::Vector2d p = zone_step(q, k1, t * dt);
            const double g = outside(f, p);
            if (g > 0) {
                b = t, gb = g, pb = p;
                if (last == 1) ga *= 0.5;
                last = 1;
            } else {
                a = t, ga = g;
                if (last == -1) gb *= 0.5;
                last = -1;
            }
            if (std::abs(g) < scale) {
                if (g <= 0) {  // on the boundary: take it as the exit point
                    b = t;
                    pb = p;
                }
                break;
            }
        }
        return {b, pb};
    }
};

// Advances one point (tip-frame coordinates q at τ = 0) through τ in [0, total]: increments of h, one RK4
// step each (or adaptive sub-steps when tol > 0) while in the zone, closed form outside it.
void advance(const Field& f, double sigma, double total, double h, double tol, Eigen::Vector2d& q)
{
    const Stepper st{f, sigma};
    const double c_hw = sigma * (f.v0 - f.rho), c_fw = -sigma * f.rho;
    Region region = classify(f, q.x(), q.y());
    double tau = 0;
    double sub = h;  // adaptive sub-step size, carried over
    const double end_eps = 1e-12 * h;
    // A bound on the loop: every pass ends an increment, enters or leaves the zone, or takes an adaptive
    // sub-step; past it (never seen) the rest is plain RK4 on the piecewise field.
    long guard = 64 + 8 * static_cast<long>(total / h) + (tol > 0 ? 100000 : 0);
    while (total - tau > end_eps) {
        if (--guard < 0) {
            while (total - tau > end_eps) {
                const double dt = std::min(h, total - tau);
                const auto w = [&st](const Eigen::Vector2d& p) { return st.w_piecewise(p); };
                q = st.rk4(q, w(q), dt, w);
                tau += dt;
            }
            break;
        }
        const double left = total - tau;
        if (region != Region::zone) {
            const bool hw = region == Region::hanging_wall;
            const double c = hw ? c_hw : c_fw;
            double t_entry = kInf, x_entry = 0;
            if (c > 0) {
                x_entry = hw ? q.y() / f.m_hw : -q.y() / f.m_fw;
                t_entry = std::max(0.0, (x_entry - q.x()) / c);
            }
            if (t_entry >= left) {
                q.x() += c * left;
                break;
            }
            q.x() = x_entry;
            tau += t_entry;
            region = Region::zone;
            continue;
        }
        // in the zone: up to the end of the current increment
        double target = (std::floor(tau / h) + 1.0) * h;
        if (target - tau < 1e-9 * h) target += h;
        target = std::min(target, total);
        double dt = target - tau;
        const Eigen::Vector2d k1 = st.w_zone(q);
        Eigen::Vector2d q1;
        if (tol > 0) {
            dt = std::min(dt, sub);
            for (;;) {
                const Eigen::Vector2d full = st.zone_step(q, k1, dt);
                const Eigen::Vector2d half = st.zone_step(q, k1, 0.5 * dt);
                q1 = st.zone_step(half, st.w_zone(half), 0.5 * dt);
                const double err = (q1 - full).norm() / 15.0;
                const double allowed = tol * dt / h;
                if (err <= allowed || dt <= 1e-7 * h) {
                    sub = err > 0 ? dt * std::min(4.0, 0.9 * std::pow(allowed / err, 0.2)) : 4.0 * dt;
                    sub = std::max(sub, 1e-7 * h);
                    break;
                }
                dt *= std::max(0.1, 0.9 * std::pow(allowed / err, 0.2));
            }
        } else {
            q1 = st.zone_step(q, k1, dt);
        }
        if (outside(f, q1) > 0) {
            const auto [theta, p] = st.exit(q, k1, dt, q1);
            q = p;
            tau += theta * dt;
            region = q.y() > 0 ? Region::hanging_wall : Region::footwall;
            continue;
        }
        q = q1;
        tau = (tau + dt >= target - 1e-9 * h) ? target : tau + dt;
    }
}

void check_stepping(double step_m, double tolerance_m)
{
    if (!(step_m > 0) || !std::isfinite(step_m)) bad_param("step_m", step_m, "must be finite and > 0");
    if (!(tolerance_m >= 0) || !std::isfinite(tolerance_m))
        bad_param("tolerance_m", tolerance_m, "must be finite and >= 0");
}

// forward (σ = +1) or backward, parameters already checked
void move_points(const TrishearParams& p, TrishearPoints& points, double step_m, double tolerance_m, bool forward)
{
    if (p.slip == 0.0 || points.empty()) return;
    const Field f = make_field(p);
    const Eigen::Vector2d t0(p.tip_x, p.tip_y);
    const Eigen::Vector2d t1 = t0 + p.ps * p.slip * f.u;
    const Eigen::Vector2d& from = forward ? t0 : t1;
    const Eigen::Vector2d& to = forward ? t1 : t0;
    const double sigma = forward ? 1.0 : -1.0;
    for (Eigen::Vector2d& pt : points) {
        const Eigen::Vector2d d = pt - from;
        Eigen::Vector2d q(d.dot(f.u), d.dot(f.n));
        advance(f, sigma, p.slip, step_m, tolerance_m, q);
        pt = to + q.x() * f.u + q.y() * f.n;
    }
}

// Restores copies of the horizons into `work` and returns (sum of squared TLS residuals, points).
std::pair<double, std::size_t> restoration_sum(const TrishearParams& p, const std::vector<TrishearPoints>& horizons,
                                               std::vector<TrishearPoints>& work, double step_m, double tolerance_m)
{
    work.resize(horizons.size());
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t h = 0; h < horizons.size(); ++h) {
        if (horizons[h].size() < 3) continue;
        work[h] = horizons[h];
        move_points(p, work[h], step_m, tolerance_m, false);
        sum += tls_line_sum_squares(work[h]);
        n += work[h].size();
    }
    return {sum, n};
}

}  // namespace

void validate_trishear(const TrishearParams& p)
{
    if (!std::isfinite(p.tip_x)) bad_param("tip_x", p.tip_x, "must be finite");
    if (!std::isfinite(p.tip_y)) bad_param("tip_y", p.tip_y, "must be finite");
    if (!(p.dip_deg > 0 && p.dip_deg <= 90)) bad_param("dip_deg", p.dip_deg, "outside (0, 90]");
    if (!(p.apical_deg > 0 && p.apical_deg < 180)) bad_param("apical_deg", p.apical_deg, "outside (0, 180)");
    if (!(p.hw_fraction > 0 && p.hw_fraction < 1)) bad_param("hw_fraction", p.hw_fraction, "outside (0, 1)");
    if (!(p.apical_deg * p.hw_fraction < 90))
        bad_param("hw_fraction", p.hw_fraction, "with apical_deg = " + number(p.apical_deg) + ": psi_hw >= 90 deg");
    if (!(p.apical_deg * (1 - p.hw_fraction) < 90))
        bad_param("hw_fraction", p.hw_fraction, "with apical_deg = " + number(p.apical_deg) + ": psi_fw >= 90 deg");
    if (!(p.ps >= 0) || !std::isfinite(p.ps)) bad_param("ps", p.ps, "must be finite and >= 0");
    if (!(p.slip >= 0) || !std::isfinite(p.slip)) bad_param("slip", p.slip, "must be finite and >= 0");
    if (!(p.exponent >= 1) || !std::isfinite(p.exponent)) bad_param("exponent", p.exponent, "must be finite and >= 1");
}

Eigen::Vector2d trishear_up_dip(double dip_deg)
{
    return {-std::cos(radians(dip_deg)), std::sin(radians(dip_deg))};
}

Eigen::Vector2d trishear_hw_normal(double dip_deg)
{
    return {std::sin(radians(dip_deg)), std::cos(radians(dip_deg))};
}

Eigen::Vector2d trishear_velocity(const TrishearParams& p, double x, double y)
{
    validate_trishear(p);
    return field_velocity(make_field(p), x, y);
}

Eigen::Vector2d trishear_final_tip(const TrishearParams& p)
{
    validate_trishear(p);
    return Eigen::Vector2d(p.tip_x, p.tip_y) + p.ps * p.slip * trishear_up_dip(p.dip_deg);
}

void trishear_forward(const TrishearParams& p, TrishearPoints& points, double step_m, double tolerance_m)
{
    validate_trishear(p);
    check_stepping(step_m, tolerance_m);
    move_points(p, points, step_m, tolerance_m, true);
}

void trishear_backward(const TrishearParams& p, TrishearPoints& points, double step_m, double tolerance_m)
{
    validate_trishear(p);
    check_stepping(step_m, tolerance_m);
    move_points(p, points, step_m, tolerance_m, false);
}

double tls_line_sum_squares(const TrishearPoints& points)
{
    const std::size_t n = points.size();
    if (n < 3) return 0.0;
    Eigen::Vector2d mean(0, 0);
    for (const Eigen::Vector2d& p : points) mean += p;
    mean /= static_cast<double>(n);
    double sxx = 0, szz = 0, sxz = 0;
    for (const Eigen::Vector2d& p : points) {
        const Eigen::Vector2d d = p - mean;
        sxx += d.x() * d.x();
        szz += d.y() * d.y();
        sxz += d.x() * d.y();
    }
    return tls_line(sxx, szz, sxz).residual_ss;
}

double trishear_restoration_misfit(const TrishearParams& p, const std::vector<TrishearPoints>& horizons, double step_m,
                                   double tolerance_m)
{
    validate_trishear(p);
    check_stepping(step_m, tolerance_m);
    std::vector<TrishearPoints> work;
    const auto [sum, n] = restoration_sum(p, horizons, work, step_m, tolerance_m);
    return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// ---- inversion -------------------------------------------------------------------------------------------

namespace {

constexpr std::size_t kAxes = 8;
using Vec = std::array<double, kAxes>;
const std::array<const char*, kAxes> kAxisNames{"tip_x", "tip_y", "dip_deg",     "apical_deg",
                                                "ps",    "slip",  "hw_fraction", "exponent"};

double node_value(const TrishearAxis& a, int k)
{
    if (!a.free()) return a.min;
    if (k == a.nodes - 1) return a.max;
    return a.min + (a.max - a.min) * static_cast<double>(k) / static_cast<double>(a.nodes - 1);
}

struct Inversion {
    const TrishearInversionOptions& o;
    std::array<TrishearAxis, kAxes> axes;
    std::vector<TrishearPoints> horizons;
    std::vector<TrishearPoints> work;
    std::size_t evaluations = 0;

    TrishearParams params(const Vec& v) const
    {
        TrishearParams p;
        p.dip_deg = v[2];
        p.apical_deg = v[3];
        p.ps = v[4];
        p.slip = v[5];
        p.hw_fraction = v[6];
        p.exponent = v[7];
        p.normal = o.normal;
        Eigen::Vector2d tip(v[0], v[1]);
        if (o.tip_is_final) tip -= p.ps * p.slip * trishear_up_dip(p.dip_deg);
        p.tip_x = tip.x();
        p.tip_y = tip.y();
        return p;
    }
    double misfit(const Vec& v)
    {
        ++evaluations;
        const auto [sum, n] = restoration_sum(params(v), horizons, work, o.step_m, 0.0);
        const double m = std::sqrt(sum / static_cast<double>(n));
        return std::isfinite(m) ? m : kInf;
    }
};

void check_axis(const char* name, const TrishearAxis& a)
{
    if (!std::isfinite(a.min) || !std::isfinite(a.max))
        throw std::invalid_argument(std::string("invert_trishear: axis ") + name + " not set (min = " + number(a.min) +
                                    ", max = " + number(a.max) + ")");
    if (a.max < a.min)
        throw std::invalid_argument(std::string("invert_trishear: axis ") + name + ": max = " + number(a.max) +
                                    " < min = " + number(a.min));
    if (a.free() && a.nodes < 2)
        throw std::invalid_argument(std::string("invert_trishear: axis ") + name +
                                    ": nodes = " + std::to_string(a.nodes) + " (a free axis needs >= 2)");
}

TrishearPoints subsample(const TrishearPoints& h, std::size_t m)
{
    if (m < 2 || h.size() <= m) return h;
    TrishearPoints out(m);
    for (std::size_t i = 0; i < m; ++i) {
        const std::size_t k = static_cast<std::size_t>(
            std::llround(static_cast<double>(i) * static_cast<double>(h.size() - 1) / static_cast<double>(m - 1)));
        out[i] = h[k];
    }
    return out;
}

}  // namespace

TrishearInversionResult invert_trishear(const std::vector<TrishearPoints>& horizons,
                                        const TrishearInversionOptions& options)
{
    const TrishearInversionOptions& o = options;
    Inversion inv{o, {o.tip_x, o.tip_y, o.dip_deg, o.apical_deg, o.ps, o.slip, o.hw_fraction, o.exponent}, {}, {}, 0};
    for (std::size_t a = 0; a < kAxes; ++a) check_axis(kAxisNames[a], inv.axes[a]);
    check_stepping(o.step_m, 0.0);
    if (o.starts < 1) throw std::invalid_argument("invert_trishear: starts = " + std::to_string(o.starts) + " < 1");
    if (o.max_evals < 1)
        throw std::invalid_argument("invert_trishear: max_evals = " + std::to_string(o.max_evals) + " < 1");
    if (!(o.xtol > 0)) throw std::invalid_argument("invert_trishear: xtol = " + number(o.xtol) + " must be > 0");
    if (!(o.spread_rel >= 0) || !(o.spread_abs >= 0))
        throw std::invalid_argument("invert_trishear: spread_rel and spread_abs must be >= 0");
    // every corner of the box is a valid model (each constraint is monotone in each parameter)
    for (unsigned corner = 0; corner < (1u << kAxes); ++corner) {
        Vec v{};
        for (std::size_t a = 0; a < kAxes; ++a) v[a] = (corner >> a) & 1u ? inv.axes[a].max : inv.axes[a].min;
        validate_trishear(inv.params(v));
    }
    std::size_t points = 0;
    for (const TrishearPoints& h : horizons) {
        for (const Eigen::Vector2d& p : h)
            if (!p.allFinite()) throw std::invalid_argument("invert_trishear: a horizon point is not finite");
        if (h.size() < 3) continue;
        inv.horizons.push_back(subsample(h, o.max_points_per_horizon));
        points += inv.horizons.back().size();
    }
    if (points == 0) throw std::invalid_argument("invert_trishear: no horizon with at least 3 points");

    // ---- grid
    std::array<int, kAxes> nodes{};
    std::array<std::size_t, kAxes> stride{};
    std::size_t total = 1;
    for (std::size_t a = kAxes; a-- > 0;) {
        nodes[a] = inv.axes[a].free() ? inv.axes[a].nodes : 1;
        stride[a] = total;
        if (total > 10000000u / static_cast<std::size_t>(nodes[a]))
            throw std::invalid_argument("invert_trishear: the grid has more than 10^7 nodes");
        total *= static_cast<std::size_t>(nodes[a]);
    }
    const auto node = [&](std::size_t index) {
        Vec v{};
        for (std::size_t a = 0; a < kAxes; ++a)
            v[a] = node_value(inv.axes[a], static_cast<int>((index / stride[a]) % static_cast<std::size_t>(nodes[a])));
        return v;
    };
    std::vector<double> grid(total);
    for (std::size_t i = 0; i < total; ++i) grid[i] = inv.misfit(node(i));

    // the starts: grid local minima (no axis neighbour lower), best first, then the best other nodes
    std::vector<std::size_t> order(total);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return grid[a] < grid[b]; });
    std::vector<std::size_t> chosen;
    const std::size_t want = static_cast<std::size_t>(o.starts);
    for (std::size_t i : order) {
        if (chosen.size() == want) break;
        bool minimum = true;
        for (std::size_t a = 0; a < kAxes && minimum; ++a) {
            const std::size_t k = (i / stride[a]) % static_cast<std::size_t>(nodes[a]);
            if (k > 0 && grid[i - stride[a]] < grid[i]) minimum = false;
            if (k + 1 < static_cast<std::size_t>(nodes[a]) && grid[i + stride[a]] < grid[i]) minimum = false;
        }
        if (minimum) chosen.push_back(i);
    }
    for (std::size_t i : order) {
        if (chosen.size() == want) break;
        if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) chosen.push_back(i);
    }

    // ---- refinement over the free axes, normalised to [0, 1]
    std::vector<std::size_t> free_axes;
    for (std::size_t a = 0; a < kAxes; ++a)
        if (inv.axes[a].free()) free_axes.push_back(a);
    const std::size_t nf = free_axes.size();
    std::vector<std::pair<Vec, double>> samples;  // every refinement evaluation
    TrishearInversionResult result;
    result.grid_evaluations = total;
    Vec best_v = node(order.front());
    double best = grid[order.front()];
    for (std::size_t i : chosen) {
        const Vec v0 = node(i);
        TrishearStart s;
        s.start = inv.params(v0);
        s.start_misfit = grid[i];
        Vec start_best = v0;
        double start_value = grid[i];
        if (nf > 0) {
            const nlopt::algorithm alg =
                o.optimizer == TrishearOptimizer::bobyqa && nf >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD;
            std::vector<double> step(nf);
            for (std::size_t k = 0; k < nf; ++k) step[k] = 0.5 / static_cast<double>(inv.axes[free_axes[k]].nodes - 1);
            const std::size_t before = inv.evaluations;
            auto f = [&](const std::vector<double>& xn) {
                Vec v = v0;
                for (std::size_t k = 0; k < nf; ++k) {
                    const TrishearAxis& ax = inv.axes[free_axes[k]];
                    v[free_axes[k]] = ax.min + std::clamp(xn[k], 0.0, 1.0) * (ax.max - ax.min);
                }
                const double m = inv.misfit(v);
                samples.emplace_back(v, m);
                if (m < start_value) {
                    start_value = m;
                    start_best = v;
                }
                return m;
            };
            using F = decltype(f);
            // A local run, then restarts from its best point (a fresh simplex or trust region) while they
            // still improve by more than ftol_abs and the start's budget lasts.
            for (int round = 0; round <= o.restarts; ++round) {
                const int used = static_cast<int>(inv.evaluations - before);
                if (used >= o.max_evals) break;
                nlopt::opt opt(alg, static_cast<unsigned>(nf));
                std::vector<double> x(nf);
                for (std::size_t k = 0; k < nf; ++k) {
                    const TrishearAxis& ax = inv.axes[free_axes[k]];
                    x[k] = std::clamp((start_best[free_axes[k]] - ax.min) / (ax.max - ax.min), 0.0, 1.0);
                }
                opt.set_lower_bounds(std::vector<double>(nf, 0.0));
                opt.set_upper_bounds(std::vector<double>(nf, 1.0));
                opt.set_initial_step(step);
                opt.set_xtol_abs(o.xtol);
                opt.set_ftol_abs(o.ftol_abs);
                opt.set_maxeval(o.max_evals - used);
                opt.set_min_objective([](const std::vector<double>& xn, std::vector<double>&,
                                         void* data) { return (*static_cast<F*>(data))(xn); },
                                      &f);
                const double entering = start_value;
                double value = 0;
                try {
                    s.nlopt_code = static_cast<int>(opt.optimize(x, value));
                } catch (const nlopt::roundoff_limited&) {
                    s.nlopt_code = static_cast<int>(nlopt::ROUNDOFF_LIMITED);
                } catch (const nlopt::forced_stop&) {
                    s.nlopt_code = static_cast<int>(nlopt::FORCED_STOP);
                } catch (const std::runtime_error&) {
                    s.nlopt_code = static_cast<int>(nlopt::FAILURE);
                }
                if (round > 0 && !(entering - start_value > o.ftol_abs)) break;
            }
            s.evaluations = static_cast<int>(inv.evaluations - before);
        }
        s.refined = inv.params(start_best);
        s.misfit = start_value;
        if (start_value < best) {
            best = start_value;
            best_v = start_best;
        }
        result.starts.push_back(s);
    }

    result.best = inv.params(best_v);
    result.best_final_tip = trishear_final_tip(result.best);
    result.misfit = best;
    result.evaluations = inv.evaluations;

    // ---- spread
    result.spread_threshold = best * (1.0 + o.spread_rel) + o.spread_abs;
    const std::array<TrishearRange*, kAxes> ranges{&result.tip_x,       &result.tip_y,   &result.dip_deg,
                                                   &result.apical_deg,  &result.ps,      &result.slip,
                                                   &result.hw_fraction, &result.exponent};
    const auto accept = [&](const Vec& v, double m) {
        if (!(m <= result.spread_threshold)) return;
        ++result.spread_samples;
        for (std::size_t a = 0; a < kAxes; ++a) {
            TrishearRange& r = *ranges[a];
            if (!(r.min <= v[a])) r.min = v[a];
            if (!(r.max >= v[a])) r.max = v[a];
        }
    };
    for (std::size_t i = 0; i < total; ++i)
        if (grid[i] <= result.spread_threshold) accept(node(i), grid[i]);
    for (const auto& [v, m] : samples) accept(v, m);
    return result;
}

// ---- horizons in ---------------------------------------------------------------------------------------

namespace {

std::string trim(const std::string& s)
{
    std::size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

std::vector<std::string> split_commas(const std::string& s)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t c = s.find(',', start);
        out.push_back(trim(s.substr(start, c == std::string::npos ? std::string::npos : c - start)));
        if (c == std::string::npos) break;
        start = c + 1;
    }
    return out;
}

}  // namespace

TrishearHorizonSet read_trishear_horizons_csv(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the horizon file");
    TrishearHorizonSet set;
    std::map<std::string, std::size_t> index;
    std::string line;
    std::size_t number_of_line = 0;
    bool header = false;
    const auto fail = [&](const std::string& what) {
        throw std::runtime_error(path + ":" + std::to_string(number_of_line) + ": " + what);
    };
    while (std::getline(in, line)) {
        ++number_of_line;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const std::vector<std::string> fields = split_commas(t);
        if (!header) {
            std::string lower = t;
            for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
            const std::vector<std::string> names = split_commas(lower);
            if (names != std::vector<std::string>{"horizon", "x", "z"})
                fail("expected the header 'horizon,x,z', got '" + t + "'");
            header = true;
            continue;
        }
        if (fields.size() != 3)
            fail("expected 3 fields 'horizon,x,z', got " + std::to_string(fields.size()) + ": '" + t + "'");
        if (fields[0].empty()) fail("empty horizon label");
        double xz[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            const std::string& f = fields[1 + k];
            char* end = nullptr;
            const double v = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
            if (f.empty() || end != f.c_str() + f.size() || !std::isfinite(v))
                fail(std::string(k == 0 ? "x" : "z") + " is not a finite number: '" + f + "'");
            xz[k] = v;
        }
        auto it = index.find(fields[0]);
        if (it == index.end()) {
            it = index.emplace(fields[0], set.names.size()).first;
            set.names.push_back(fields[0]);
            set.horizons.emplace_back();
        }
        set.horizons[it->second].emplace_back(xz[0], xz[1]);
    }
    if (!header) {
        number_of_line = std::max<std::size_t>(number_of_line, 1);
        fail("no header line 'horizon,x,z'");
    }
    return set;
}

TrishearPoints horizon_points(const Horizon& h, bool raw)
{
    const std::vector<double>& z = raw ? h.z_raw : h.z;
    TrishearPoints out;
    const std::size_t n = std::min(h.x.size(), z.size());
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(z[i]) && std::isfinite(h.x[i])) out.emplace_back(h.x[i], z[i]);
    return out;
}

}  // namespace stratadem
