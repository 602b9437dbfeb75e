//! \file horizons.cpp  Horizon extraction: binning, running median, fault window, offset and split.
#include "repro/horizons.hpp"

#include "core/geometry/cell_key.hpp"

#include "repro/disjoint_sets.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(double v)
{
    return std::isfinite(v);
}

void check_frame(const Frame& f)
{
    const std::size_t n = f.x.size();
    for (const std::size_t m : {f.y.size(), f.radius.size(), f.layer.size(), f.package.size(), f.body.size()})
        if (m != n) throw std::invalid_argument("horizons: per-particle vectors of the frame differ in length");
}

struct Grid {
    double origin = 0, w = 0;
    long k0 = 0;
    int nb = 0;
    int bin(double x) const { return static_cast<int>(std::floor((x - origin) / w) - k0); }
    double centre(int b) const { return origin + (static_cast<double>(b + k0) + 0.5) * w; }
};

Grid make_grid(const Frame& f, double w, double origin)
{
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.body[i] < 0) lo = std::min(lo, f.x[i]), hi = std::max(hi, f.x[i]);
    if (!(hi >= lo)) throw std::invalid_argument("horizons: the frame has no free elements");
    Grid g;
    g.origin = origin;
    g.w = w;
    g.k0 = static_cast<long>(std::floor((lo - origin) / w));
    const long k1 = static_cast<long>(std::floor((hi - origin) / w));
    g.nb = static_cast<int>(k1 - g.k0 + 1);
    return g;
}

//! Median top-row height per bin of the given members; fills h.x, h.count, h.z_raw.
void bin_tops(const Frame& f, const std::vector<int>& members, const Grid& g, const HorizonOptions& o, Horizon& h)
{
    const double band = o.top_band > 0 ? o.top_band : 0.5 * g.w;
    std::vector<std::vector<double>> tops(g.nb);
    for (const int i : members) {
        const int b = g.bin(f.x[i]);
        if (b >= 0 && b < g.nb) tops[b].push_back(f.y[i] + f.radius[i]);
    }
    h.bin_width = g.w;
    h.x.resize(g.nb);
    h.count.resize(g.nb);
    h.z_raw.assign(g.nb, metrics_nan);
    for (int b = 0; b < g.nb; ++b) {
        h.x[b] = g.centre(b);
        h.count[b] = static_cast<int>(tops[b].size());
        if (h.count[b] < std::max(1, o.min_elements)) continue;
        const double top = *std::max_element(tops[b].begin(), tops[b].end());
        std::vector<double> row;
        for (const double t : tops[b])
            if (t >= top - band) row.push_back(t);
        h.z_raw[b] = median_of(row);
    }
}

//! Horizon::ends_apart: the component with most of the members within `reach` of the footwall-most
//! member against the one with most within reach of the hanging-wall-most member.
bool ends_apart(const Frame& f, const std::vector<int>& members, const std::vector<int>& labels, int n_labels,
                double reach)
{
    if (members.empty() || n_labels < 2) return false;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const int i : members) lo = std::min(lo, f.x[i]), hi = std::max(hi, f.x[i]);
    std::vector<int> at_fw(n_labels, 0), at_hw(n_labels, 0);
    for (std::size_t a = 0; a < members.size(); ++a) {
        const double x = f.x[members[a]];
        if (x <= lo + reach) ++at_fw[labels[a]];
        if (x >= hi - reach) ++at_hw[labels[a]];
    }
    const auto fw = std::max_element(at_fw.begin(), at_fw.end()) - at_fw.begin();
    const auto hw = std::max_element(at_hw.begin(), at_hw.end()) - at_hw.begin();
    return fw != hw;
}

}  // namespace

double FaultTrace::x_at(double y) const
{
    return tip_x - y / std::tan(dip_deg * kPi / 180.0);
}

double mean_free_radius(const Frame& f)
{
    double sum = 0;
    long n = 0;
    for (std::size_t i = 0; i < f.radius.size() && i < f.body.size(); ++i)
        if (f.body[i] < 0) sum += f.radius[i], ++n;
    return n ? sum / static_cast<double>(n) : 0.0;
}

void mirror_frame_x(Frame& frame, double centre)
{
    for (double& x : frame.x) x = 2.0 * centre - x;
    for (double& v : frame.vx) v = -v;
}

double median_of(std::vector<double> v)
{
    v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !finite(a); }), v.end());
    if (v.empty()) return metrics_nan;
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
    const double hi = v[m];
    if (v.size() % 2) return hi;
    const double lo = *std::max_element(v.begin(), v.begin() + static_cast<long>(m));
    return 0.5 * (lo + hi);
}

std::vector<double> running_median(const std::vector<double>& v, int window, int barrier)
{
    const int n = static_cast<int>(v.size());
    const int half = std::max(0, window / 2);
    std::vector<double> out(v.size(), metrics_nan);
    std::vector<double> buf;
    for (int i = 0; i < n; ++i) {
        if (!finite(v[i])) continue;
        // symmetric window, shrunk near the ends and the barrier (keeps linear trends exact there)
        int first = 0, last = n - 1;
        if (barrier > 0 && barrier < n) (i < barrier ? last : first) = i < barrier ? barrier - 1 : barrier;
        const int hw = std::min({half, i - first, last - i});
        const int lo = i - hw, hi = i + hw;
        buf.clear();
        for (int j = lo; j <= hi; ++j)
            if (finite(v[j])) buf.push_back(v[j]);
        out[i] = median_of(buf);
    }
    return out;
}

void finish_horizon(Horizon& h, const FaultTrace& fault, const HorizonOptions& o)
{
    const int n = static_cast<int>(h.x.size());
    if (h.z_raw.size() != h.x.size()) throw std::invalid_argument("finish_horizon: x and z_raw differ in length");
    if (h.count.size() != h.x.size()) h.count.assign(h.x.size(), std::max(1, o.min_elements));
    if (!(h.bin_width > 0)) h.bin_width = n > 1 ? (h.x.back() - h.x.front()) / (n - 1) : 1.0;
    const double w = h.bin_width;
    h.z = running_median(h.z_raw, o.smooth_bins);
    h.jump = 0;
    h.jumped = false;
    h.jump_x = metrics_nan;
    if (n == 0) return;

    // regional height: footwall far field of the section (hanging-wall far field if the layer is absent there)
    std::vector<double> fw, hw, all;
    for (int i = 0; i < n; ++i) {
        if (!finite(h.z[i])) continue;
        all.push_back(h.z[i]);
        if (h.x[i] <= h.x.front() + o.far_field) fw.push_back(h.z[i]);
        if (h.x[i] >= h.x.back() - o.far_field) hw.push_back(h.z[i]);
    }
    if (fw.empty() && h.package == 0) {
        // a pregrowth layer whose footwall end has moved away from the section's end (the top layer of a
        // flexural-slip cover slides towards the fault): its own first far_field metres, if they lie
        // well inside the footwall (growth layers keep the hanging-wall fallback: on the footwall they
        // are patchy)
        int first = 0;
        while (first < n && !finite(h.z[first])) ++first;
        if (first < n && h.x[first] < fault.tip_x - o.far_field)
            for (int i = first; i < n && h.x[i] <= h.x[first] + o.far_field; ++i)
                if (finite(h.z[i])) fw.push_back(h.z[i]);
    }
    h.z_ref = !fw.empty() ? median_of(fw) : (!hw.empty() ? median_of(hw) : median_of(all));

    // fault window: from the line through the tip at window_dip (up-dip, towards the footwall) to the
    // hanging-wall cut-off of the basement top, widened by a margin
    const double margin = o.window_margin_bins * w;
    const double zr = finite(h.z_ref) ? std::max(0.0, h.z_ref) : 0.0;
    h.window_x0 = fault.tip_x - zr / std::tan(o.window_dip_deg * kPi / 180.0) - margin;
    h.window_x1 = fault.tip_x + fault.slip * std::cos(fault.dip_deg * kPi / 180.0) + margin;
    int prev = -1, cut = -1;
    for (int i = 0; i < n; ++i) {
        if (!finite(h.z[i])) continue;
        if (prev >= 0 && h.x[prev] >= h.window_x0 && h.x[i] <= h.window_x1) {
            const double dz = std::fabs(h.z[i] - h.z[prev]);
            if (dz > h.jump) h.jump = dz, h.jump_x = 0.5 * (h.x[i] + h.x[prev]), cut = i;
        }
        prev = i;
    }
    const double threshold = o.offset_threshold > 0 ? o.offset_threshold : 2.0 * w;
    h.jumped = h.jump > threshold;
    h.offset = h.jumped || h.disconnected;
    if (h.offset && cut >= 0) {
        // cut at the largest jump in the window; smooth each side on its own
        h.split = cut;
        h.split_x = h.jump_x;
        h.z = running_median(h.z_raw, o.smooth_bins, h.split);
    } else {
        // continuous (or disconnected without a valid pair in the window): the fault line at z_ref
        h.split_x = fault.x_at(finite(h.z_ref) ? h.z_ref : 0.0);
        h.split = static_cast<int>(std::upper_bound(h.x.begin(), h.x.end(), h.split_x) - h.x.begin());
    }
    h.z_fault_fw = h.z_fault_hw = metrics_nan;
    for (int i = std::min(h.split, n) - 1; i >= 0; --i)
        if (finite(h.z[i])) {
            h.z_fault_fw = h.z[i];
            break;
        }
    for (int i = std::max(h.split, 0); i < n; ++i)
        if (finite(h.z[i])) {
            h.z_fault_hw = h.z[i];
            break;
        }
}

Horizon make_horizon(const std::vector<double>& x, const std::vector<double>& z_raw, const FaultTrace& fault,
                     const HorizonOptions& options)
{
    Horizon h;
    h.x = x;
    h.z_raw = z_raw;
    h.bin_width = options.bin_width > 0 ? options.bin_width : 0.0;
    finish_horizon(h, fault, options);
    return h;
}

double horizon_bin_width(const Frame& frame, const HorizonOptions& options)
{
    if (options.bin_width > 0) return options.bin_width;
    const double r = mean_free_radius(frame);
    if (!(r > 0)) throw std::invalid_argument("horizons: the frame has no free elements");
    return 2.0 * r;
}

std::vector<int> contact_labels(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& r, const std::vector<int>& members, double tolerance)
{
    const int m = static_cast<int>(members.size());
    if (m == 0) return {};
    double rmax = 0;
    for (const int i : members) rmax = std::max(rmax, r[i]);
    const double cell = std::max(1e-9, 2.0 * rmax * (1.0 + tolerance));
    std::unordered_map<long long, std::vector<int>> cells;
    auto key = [](long long cx, long long cy) { return cell_key(cx, cy); };
    std::vector<long long> cx(m), cy(m);
    for (int a = 0; a < m; ++a) {
        cx[a] = static_cast<long long>(std::floor(x[members[a]] / cell));
        cy[a] = static_cast<long long>(std::floor(y[members[a]] / cell));
        cells[key(cx[a], cy[a])].push_back(a);
    }
    DisjointSets sets(m);
    for (int a = 0; a < m; ++a) {
        const int i = members[a];
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                const auto it = cells.find(key(cx[a] + dx, cy[a] + dy));
                if (it == cells.end()) continue;
                for (const int b : it->second) {
                    if (b <= a) continue;
                    const int j = members[b];
                    const double reach = (1.0 + tolerance) * (r[i] + r[j]);
                    const double ddx = x[i] - x[j], ddy = y[i] - y[j];
                    if (ddx * ddx + ddy * ddy < reach * reach) sets.unite(a, b);
                }
            }
    }
    std::unordered_map<int, int> label;
    std::vector<int> out(m);
    for (int a = 0; a < m; ++a) {
        const auto it = label.emplace(sets.find(a), static_cast<int>(label.size())).first;
        out[a] = it->second;
    }
    return out;
}

std::vector<Horizon> extract_horizons(const Frame& frame, const FaultTrace& fault, const HorizonOptions& options)
{
    check_frame(frame);
    const double w = horizon_bin_width(frame, options);
    const Grid g = make_grid(frame, w, options.origin);
    std::vector<int> layers;
    std::unordered_map<int, std::vector<int>> members;
    for (std::size_t i = 0; i < frame.x.size(); ++i) {
        if (frame.body[i] >= 0) continue;
        auto& m = members[frame.layer[i]];
        if (m.empty()) layers.push_back(frame.layer[i]);
        m.push_back(static_cast<int>(i));
    }
    std::sort(layers.begin(), layers.end());

    // pregrowth slivers (valid bins over < sliver_coverage of the section) join the layer below
    auto coverage = [&](const std::vector<int>& mem) {
        std::vector<int> count(g.nb, 0);
        for (const int i : mem) {
            const int b = g.bin(frame.x[i]);
            if (b >= 0 && b < g.nb) ++count[b];
        }
        int valid = 0;
        for (const int c : count) valid += c >= std::max(1, options.min_elements);
        return static_cast<double>(valid) / g.nb;
    };
    auto pregrowth = [&](int layer) {
        for (const int i : members[layer])
            if (frame.package[i] != 0) return false;
        return true;
    };
    std::vector<int> pre;
    for (const int l : layers)
        if (pregrowth(l)) pre.push_back(l);
    std::unordered_map<int, std::vector<int>> merged_into;
    if (pre.size() >= 2) {
        std::vector<char> sliver(pre.size());
        for (std::size_t k = 0; k < pre.size(); ++k) sliver[k] = coverage(members[pre[k]]) < options.sliver_coverage;
        for (std::size_t k = 0; k < pre.size(); ++k) {
            if (!sliver[k]) continue;
            int target = -1;
            for (int j = static_cast<int>(k) - 1; j >= 0 && target < 0; --j)
                if (!sliver[j]) target = pre[j];
            for (std::size_t j = k + 1; j < pre.size() && target < 0; ++j)
                if (!sliver[j]) target = pre[j];
            if (target < 0) continue;  // all slivers: keep them as they are
            auto& into = members[target];
            into.insert(into.end(), members[pre[k]].begin(), members[pre[k]].end());
            merged_into[target].push_back(pre[k]);
            members[pre[k]].clear();
        }
    }

    std::vector<Horizon> out;
    out.reserve(layers.size());
    for (const int layer : layers) {
        const auto& mem = members[layer];
        if (mem.empty()) continue;  // merged into another layer
        Horizon h;
        h.layer = layer;
        h.merged = merged_into[layer];
        int package = 0;
        for (const int i : mem) package = std::max(package, frame.package[i]);
        h.package = package;
        bin_tops(frame, mem, g, options, h);
        const std::vector<int> labels = contact_labels(frame.x, frame.y, frame.radius, mem, options.contact_tolerance);
        std::vector<int> comps;
        for (const int l : labels) {
            if (l >= static_cast<int>(comps.size())) comps.resize(l + 1, 0);
            ++comps[l];
        }
        h.ends_apart = ends_apart(frame, mem, labels, static_cast<int>(comps.size()), options.far_field);
        std::sort(comps.begin(), comps.end(), std::greater<int>());
        h.components = static_cast<int>(comps.size());
        const double big = std::max<double>(options.component_min, options.component_fraction * mem.size());
        h.disconnected = comps.size() >= 2 && comps[1] >= big;
        finish_horizon(h, fault, options);
        out.push_back(std::move(h));
    }
    return out;
}

Horizon package_surface(const Frame& frame, int max_package, const FaultTrace& fault, const HorizonOptions& options)
{
    check_frame(frame);
    const double w = horizon_bin_width(frame, options);
    const Grid g = make_grid(frame, w, options.origin);
    std::vector<int> mem;
    for (std::size_t i = 0; i < frame.x.size(); ++i)
        if (frame.body[i] < 0 && frame.package[i] <= max_package) mem.push_back(static_cast<int>(i));
    Horizon h;
    h.layer = -1;
    h.package = max_package;
    bin_tops(frame, mem, g, options, h);
    finish_horizon(h, fault, options);
    return h;
}

}  // namespace stratadem
