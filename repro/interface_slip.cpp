//! \file interface_slip.cpp  Slip on the layer interfaces from the particle tracks (interface_slip.hpp).
#include "repro/interface_slip.hpp"

#include "core/geometry/cell_key.hpp"
#include "repro/horizons.hpp"
#include "repro/metrics.hpp"
#include "repro/tls_line.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace stratadem {
namespace {

//! The pregrowth elements present and free in both frames: positions in `from`, displacements, layer.
struct Tracks {
    std::vector<double> x, y, ux, uy, r;
    std::vector<int> layer;
    std::size_t size() const { return x.size(); }
};

void check_lengths(const Frame& f)
{
    for (const std::size_t m :
         {f.y.size(), f.radius.size(), f.body.size(), f.id.size(), f.layer.size(), f.package.size()})
        if (m != f.x.size()) throw std::invalid_argument("interface_slip: per-particle vectors differ in length");
}

Tracks pregrowth_tracks(const Frame& from, const Frame& to)
{
    check_lengths(from);
    check_lengths(to);
    std::unordered_map<std::int64_t, std::size_t> later;
    later.reserve(to.id.size());
    for (std::size_t i = 0; i < to.id.size(); ++i)
        if (to.body[i] < 0) later.emplace(to.id[i], i);
    Tracks t;
    for (std::size_t i = 0; i < from.id.size(); ++i) {
        if (from.body[i] >= 0 || from.package[i] != 0) continue;
        const auto it = later.find(from.id[i]);
        if (it == later.end()) continue;
        t.x.push_back(from.x[i]);
        t.y.push_back(from.y[i]);
        t.ux.push_back(to.x[it->second] - from.x[i]);
        t.uy.push_back(to.y[it->second] - from.y[i]);
        t.r.push_back(from.radius[i]);
        t.layer.push_back(from.layer[i]);
    }
    return t;
}

//! A uniform grid of cells `cell` m wide over the points (x[a], y[a]) (tracks, pair midpoints).
class CellGrid {
public:
    CellGrid(const std::vector<double>& x, const std::vector<double>& y, double cell) : cell_(cell)
    {
        for (std::size_t a = 0; a < x.size(); ++a) cells_[key_of(x[a], y[a])].push_back(static_cast<int>(a));
    }
    //! Calls f(b) for every element of the 3 x 3 cells around (x, y) (radius <= cell).
    template <class F> void around(double x, double y, F&& f) const
    {
        const long long cx = coord(x), cy = coord(y);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                const auto it = cells_.find(cell_key(cx + dx, cy + dy));
                if (it == cells_.end()) continue;
                for (const int b : it->second) f(b);
            }
    }

private:
    long long coord(double v) const { return static_cast<long long>(std::floor(v / cell_)); }
    long long key_of(double x, double y) const { return cell_key(coord(x), coord(y)); }
    double cell_;
    std::unordered_map<long long, std::vector<int>> cells_;
};

//! A pair of touching elements across one interface, by the index of its lower layer in the sorted layer list.
struct CrossPair {
    int lower = 0, upper = 0;  //!< track indices
    double cx = 0, cy = 0;     //!< midpoint in `from`
};

//! The affine displacement of layer `layer`'s tracks within `radius` of (cx, cy), evaluated there; false when
//! fewer than `min_points` or degenerate.
bool side_displacement(const Tracks& t, const CellGrid& grid, int layer, double cx, double cy, double radius,
                       int min_points, double u[2])
{
    std::vector<double> X, Y, ux, uy;
    grid.around(cx, cy, [&](int b) {
        if (t.layer[b] != layer) return;
        const double dx = t.x[b] - cx, dy = t.y[b] - cy;
        if (dx * dx + dy * dy > radius * radius) return;
        X.push_back(dx);
        Y.push_back(dy);
        ux.push_back(t.ux[b]);
        uy.push_back(t.uy[b]);
    });
    if (static_cast<int>(X.size()) < min_points) return false;
    double e[4], tr[2];
    if (!fit_displacement_gradient(X, Y, ux, uy, e, tr)) return false;
    u[0] = tr[0];  // X, Y relative to the midpoint: the field there is the translation
    u[1] = tr[1];
    return true;
}

//! The unit tangent (t_x >= 0) of the total-least-squares line through `pts` midpoints; false if < 3 or
//! without a direction.
bool tls_tangent(const std::vector<const CrossPair*>& pts, double t[2])
{
    if (pts.size() < 3) return false;
    double mx = 0, my = 0;
    for (const CrossPair* p : pts) mx += p->cx, my += p->cy;
    mx /= pts.size(), my /= pts.size();
    double sxx = 0, syy = 0, sxy = 0;
    for (const CrossPair* p : pts) {
        const double dx = p->cx - mx, dy = p->cy - my;
        sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
    }
    if (!(sxx + syy > 0)) return false;
    const TlsLine line = tls_line(sxx, syy, sxy);
    t[0] = line.dir_x;
    t[1] = line.dir_y;
    return true;
}

}  // namespace

InterfaceSlipIncrement interface_slip_increment(const Frame& from, const Frame& to, double width,
                                                const InterfaceSlipOptions& o)
{
    if (!(width > 0) || !(o.bin_width > 0) || !(o.contact_tolerance >= 0) || o.min_points < 3)
        throw std::invalid_argument("interface_slip: width and bin_width must be > 0, contact_tolerance >= 0, "
                                    "min_points >= 3");
    const Tracks t = pregrowth_tracks(from, to);
    InterfaceSlipIncrement out;
    out.bins = static_cast<int>(std::ceil(width / o.bin_width));
    if (t.size() == 0) return out;
    double rsum = 0, rmax = 0;
    for (const double r : t.r) rsum += r, rmax = std::max(rmax, r);
    out.fit_radius = o.fit_radius > 0 ? o.fit_radius : 4.0 * rsum / t.size();
    const double cell = std::max(2.0 * out.fit_radius, 2.0 * (1 + o.contact_tolerance) * rmax);
    const CellGrid grid(t.x, t.y, cell);

    std::vector<int> layers(t.layer);
    std::sort(layers.begin(), layers.end());
    layers.erase(std::unique(layers.begin(), layers.end()), layers.end());
    std::map<int, int> next_layer;  // layer id -> the next pregrowth layer id present
    for (std::size_t k = 0; k + 1 < layers.size(); ++k) next_layer[layers[k]] = layers[k + 1];

    std::map<int, std::vector<CrossPair>> pairs;  // lower layer id -> its interface's pairs
    for (std::size_t a = 0; a < t.size(); ++a) {
        const auto up = next_layer.find(t.layer[a]);
        if (up == next_layer.end()) continue;
        grid.around(t.x[a], t.y[a], [&](int b) {
            if (t.layer[b] != up->second) return;
            const double dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
            const double reach = (1 + o.contact_tolerance) * (t.r[a] + t.r[b]);
            if (dx * dx + dy * dy >= reach * reach) return;
            pairs[t.layer[a]].push_back(
                CrossPair{static_cast<int>(a), b, 0.5 * (t.x[a] + t.x[b]), 0.5 * (t.y[a] + t.y[b])});
        });
    }

    const double trace_radius = 2.0 * out.fit_radius;
    for (auto& [lower_layer, list] : pairs) {
        InterfaceIncrement inc;
        inc.lower_layer = lower_layer;
        inc.upper_layer = next_layer.at(lower_layer);
        inc.slip.assign(out.bins, 0.0);
        inc.count.assign(out.bins, 0);
        std::vector<double> far_heights, heights;
        // the interface's midpoints on a grid of their own, for the tangent
        std::vector<double> mx, my;
        for (const CrossPair& p : list) mx.push_back(p.cx), my.push_back(p.cy);
        const CellGrid trace(mx, my, trace_radius);
        for (const CrossPair& p : list) {
            heights.push_back(p.cy);
            if (p.cx <= o.far_field) far_heights.push_back(p.cy);
            std::vector<const CrossPair*> near;
            trace.around(p.cx, p.cy, [&](int q) {
                const double ddx = mx[q] - p.cx, ddy = my[q] - p.cy;
                if (ddx * ddx + ddy * ddy <= trace_radius * trace_radius) near.push_back(&list[q]);
            });
            double tangent[2], u_low[2], u_up[2];
            if (!tls_tangent(near, tangent)) continue;
            if (!side_displacement(t, grid, t.layer[p.lower], p.cx, p.cy, out.fit_radius, o.min_points, u_low))
                continue;
            if (!side_displacement(t, grid, t.layer[p.upper], p.cx, p.cy, out.fit_radius, o.min_points, u_up)) continue;
            const int bin = static_cast<int>(std::floor(p.cx / o.bin_width));
            if (bin < 0 || bin >= out.bins) continue;
            inc.slip[bin] += (u_up[0] - u_low[0]) * tangent[0] + (u_up[1] - u_low[1]) * tangent[1];
            ++inc.count[bin];
            ++inc.pairs;
        }
        for (int b = 0; b < out.bins; ++b) inc.slip[b] = inc.count[b] ? inc.slip[b] / inc.count[b] : metrics_nan;
        inc.z_ref = median_of(far_heights.empty() ? heights : far_heights);
        out.interfaces.push_back(std::move(inc));
    }
    return out;
}

void InterfaceSlipAccumulator::add(const InterfaceSlipIncrement& inc)
{
    for (const InterfaceIncrement& i : inc.interfaces) {
        auto it = std::find_if(profiles_.begin(), profiles_.end(),
                               [&](const InterfaceSlipProfile& p) { return p.lower_layer == i.lower_layer; });
        if (it == profiles_.end()) {
            InterfaceSlipProfile p;
            p.lower_layer = i.lower_layer;
            p.upper_layer = i.upper_layer;
            p.z_ref = i.z_ref;
            p.slip.assign(i.slip.size(), 0.0);
            p.increments.assign(i.slip.size(), 0);
            it = profiles_.insert(std::upper_bound(profiles_.begin(), profiles_.end(), p,
                                                   [](const InterfaceSlipProfile& a, const InterfaceSlipProfile& b) {
                                                       return a.lower_layer < b.lower_layer;
                                                   }),
                                  std::move(p));
        }
        if (it->slip.size() != i.slip.size()) throw std::invalid_argument("interface_slip: increments differ in bins");
        for (std::size_t b = 0; b < i.slip.size(); ++b)
            if (i.count[b] > 0) it->slip[b] += i.slip[b], ++it->increments[b];
    }
}

InterfaceSlipZone interface_slip_zone(const std::vector<double>& slip, double bin_width, double threshold, double x_lo,
                                      double x_hi, SlipSense sense)
{
    InterfaceSlipZone z;
    const int n = static_cast<int>(slip.size());
    auto window_bin = [&](int b) {
        const double c = (b + 0.5) * bin_width;
        return b >= 0 && b < n && c >= x_lo && c <= x_hi;
    };
    auto sensed = [&](int b) {
        return sense == SlipSense::either ? std::fabs(slip[b]) : sense == SlipSense::up_dip ? -slip[b] : slip[b];
    };
    for (int b = 0; b < n; ++b) {
        if (!window_bin(b) || !std::isfinite(slip[b])) continue;
        z.most_negative = std::min(z.most_negative, slip[b]);
        z.most_positive = std::max(z.most_positive, slip[b]);
        if (std::fabs(slip[b]) > z.max_abs) z.max_abs = std::fabs(slip[b]), z.x_max = (b + 0.5) * bin_width;
        if (sensed(b) >= threshold) {
            if (z.first < 0) z.first = b;
            z.last = b;
        }
    }
    if (z.first < 0) return z;
    z.at_window_edge = !window_bin(z.first - 1) || !window_bin(z.last + 1);
    z.x0 = z.first * bin_width;
    z.x1 = (z.last + 1) * bin_width;
    return z;
}

InterfaceSlipFarField interface_slip_far_field(const std::vector<double>& slip, double bin_width, double far_field)
{
    const double width = slip.size() * bin_width;
    std::vector<double> side[2];
    for (std::size_t b = 0; b < slip.size(); ++b) {
        const double c = (b + 0.5) * bin_width;
        if (!std::isfinite(slip[b])) continue;
        if (c <= far_field)
            side[0].push_back(slip[b]);
        else if (c >= width - far_field)
            side[1].push_back(slip[b]);
    }
    InterfaceSlipFarField f;
    double mean[2] = {0, 0}, ss = 0;
    for (int k = 0; k < 2; ++k) {
        for (const double v : side[k]) mean[k] += v;
        if (!side[k].empty()) mean[k] /= side[k].size();
        for (const double v : side[k]) ss += (v - mean[k]) * (v - mean[k]);
    }
    f.footwall_mean = mean[0];
    f.hanging_wall_mean = mean[1];
    const int dof = static_cast<int>(side[0].size() + side[1].size()) - 2;
    if (side[0].size() >= 2 && side[1].size() >= 2 && dof > 0) f.noise = std::sqrt(ss / dof);
    return f;
}

}  // namespace stratadem
