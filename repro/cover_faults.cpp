//! \file cover_faults.cpp  The faults of the cover from its incremental strain (cover_faults.hpp).
#include "repro/cover_faults.hpp"

#include "repro/tls_line.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;

//! A run of strained bins of one slab.
struct StrainedRun {
    double x = 0.0;       //!< γ-weighted centre, m
    double strain = 0.0;  //!< Σ γ x bin width, m
};

//! Dip in [0, 90] degrees and sense of the total-least-squares line through (x, y) (points indexed by `use`).
template <class Use>
bool dip_of(const std::vector<double>& x, const std::vector<double>& y, Use use, double& dip, FaultSense& sense)
{
    double mx = 0, my = 0;
    int n = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
        if (use(k)) mx += x[k], my += y[k], ++n;
    if (n < 3) return false;
    mx /= n, my /= n;
    double sxx = 0, syy = 0, sxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
        if (use(k))
            sxx += (x[k] - mx) * (x[k] - mx), syy += (y[k] - my) * (y[k] - my), sxy += (x[k] - mx) * (y[k] - my);
    const TlsLine l = tls_line(sxx, syy, sxy);
    dip = std::atan2(std::fabs(l.dir_y), l.dir_x) * 180.0 / kPi;
    sense = l.dir_y <= 0 ? FaultSense::synthetic : FaultSense::antithetic;  // dir_x >= 0: descends towards +x
    return true;
}

}  // namespace

const char* fault_sense_name(FaultSense s)
{
    return s == FaultSense::synthetic ? "synthetic" : "antithetic";
}

CoverFaults cover_fault_traces(const StrainField& f, const CoverFaultOptions& o)
{
    if (!(o.gamma_min >= 0) || !(o.median_factor >= 0) || !(o.min_dip_deg > 0 && o.min_dip_deg < 90) ||
        o.max_gap_slabs < 0 || !(o.max_run_width > 0) || !(o.min_height >= 0) || !(o.near_surface_depth > 0))
        throw std::invalid_argument(
            "cover faults: gamma_min and median_factor must be >= 0, min_dip_deg in (0, 90), "
            "max_gap_slabs >= 0, max_run_width > 0 m, min_height >= 0 m, near_surface_depth > 0 m");
    CoverFaults out;
    const int n = static_cast<int>(f.id.size());
    if (n == 0) return out;
    double rsum = 0, x_lo = std::numeric_limits<double>::infinity(), y_lo = x_lo;
    double x_hi = -x_lo, y_hi = -x_lo;
    for (int a = 0; a < n; ++a) {
        rsum += f.r[a];
        x_lo = std::min(x_lo, f.x[a]), x_hi = std::max(x_hi, f.x[a]);
        y_lo = std::min(y_lo, f.y[a]), y_hi = std::max(y_hi, f.y[a]);
    }
    out.bin_width = o.bin_width > 0 ? o.bin_width : std::max(25.0, rsum / n);
    out.slab_height = o.slab_height > 0 ? o.slab_height : 2.0 * out.bin_width;
    out.max_run_width = o.max_run_width;
    out.threshold = std::max(o.gamma_min, o.median_factor * median_of(f.gamma));
    if (!std::isfinite(out.threshold)) out.threshold = o.gamma_min;

    // mean γ of each (slab, bin) cell; the cover's top of each bin column
    const int bins = static_cast<int>((x_hi - x_lo) / out.bin_width) + 1;
    const int slabs = static_cast<int>((y_hi - y_lo) / out.slab_height) + 1;
    std::vector<double> gsum(static_cast<std::size_t>(bins) * slabs, 0.0);
    std::vector<int> count(gsum.size(), 0);
    std::vector<double> top(bins, -std::numeric_limits<double>::infinity());
    for (int a = 0; a < n; ++a) {
        const int b = static_cast<int>((f.x[a] - x_lo) / out.bin_width);
        const int s = static_cast<int>((f.y[a] - y_lo) / out.slab_height);
        top[b] = std::max(top[b], f.y[a] + f.r[a]);
        if (!std::isfinite(f.gamma[a])) continue;
        gsum[static_cast<std::size_t>(s) * bins + b] += f.gamma[a];
        ++count[static_cast<std::size_t>(s) * bins + b];
    }
    // γ of each cell: the mean over the particles of it and its 8 neighbours
    std::vector<double> gamma(gsum.size(), metrics_nan);
    for (int s = 0; s < slabs; ++s)
        for (int b = 0; b < bins; ++b) {
            double g = 0;
            int c = 0;
            for (int ds = -1; ds <= 1; ++ds)
                for (int db = -1; db <= 1; ++db) {
                    const int t = s + ds, u = b + db;
                    if (t < 0 || t >= slabs || u < 0 || u >= bins) continue;
                    g += gsum[static_cast<std::size_t>(t) * bins + u],
                        c += count[static_cast<std::size_t>(t) * bins + u];
                }
            if (count[static_cast<std::size_t>(s) * bins + b] > 0)
                gamma[static_cast<std::size_t>(s) * bins + b] = g / c;
        }
    auto strained = [&](int s, int b) { return gamma[static_cast<std::size_t>(s) * bins + b] > out.threshold; };
    auto bin_x = [&](int b) { return x_lo + (b + 0.5) * out.bin_width; };
    auto slab_y = [&](int s) { return y_lo + (s + 0.5) * out.slab_height; };

    // the runs of each slab: strained bins, gaps of up to two bins bridged
    std::vector<std::vector<StrainedRun>> runs(slabs);
    for (int s = 0; s < slabs; ++s)
        for (int b = 0; b < bins;) {
            if (!strained(s, b)) {
                ++b;
                continue;
            }
            int last = b;
            double gx = 0, g = 0;
            for (int c = b; c < bins && (strained(s, c) || (c + 1 < bins && strained(s, c + 1)) ||
                                         (c + 2 < bins && strained(s, c + 2)));
                 ++c)
                if (strained(s, c)) {
                    const double gc = gamma[static_cast<std::size_t>(s) * bins + c];
                    gx += gc * bin_x(c), g += gc, last = c;
                }
            if ((last - b + 1) * out.bin_width > out.max_run_width)
                ++out.wide_runs;
            else
                runs[s].push_back({gx / g, g * out.bin_width});
            b = last + 1;
        }

    // link the runs upward: the closest pairs first, each trace and run used once per slab
    struct Open {
        std::vector<int> slab;
        std::vector<double> x;
        double strain = 0.0;
    };
    std::vector<Open> traces;
    const double run_per_slab = out.slab_height / std::tan(o.min_dip_deg * kPi / 180.0);
    for (int s = 0; s < slabs; ++s) {
        std::vector<std::tuple<double, int, int>> pairs;  // (|dx|, trace, run)
        for (int t = 0; t < static_cast<int>(traces.size()); ++t) {
            const int gap = s - traces[t].slab.back();
            if (gap < 1 || gap > 1 + o.max_gap_slabs) continue;
            for (int k = 0; k < static_cast<int>(runs[s].size()); ++k) {
                const double dx = std::fabs(runs[s][k].x - traces[t].x.back());
                if (dx <= gap * run_per_slab) pairs.emplace_back(dx, t, k);
            }
        }
        std::sort(pairs.begin(), pairs.end());
        std::vector<char> trace_used(traces.size(), 0), run_used(runs[s].size(), 0);
        for (const auto& [dx, t, k] : pairs) {
            if (trace_used[t] || run_used[k]) continue;
            trace_used[t] = run_used[k] = 1;
            traces[t].slab.push_back(s), traces[t].x.push_back(runs[s][k].x), traces[t].strain += runs[s][k].strain;
        }
        for (int k = 0; k < static_cast<int>(runs[s].size()); ++k)
            if (!run_used[k]) traces.push_back({{s}, {runs[s][k].x}, runs[s][k].strain});
    }

    // the cover's top at x: the lowest of the highest element edges of the bins within 2 of x's that have
    // elements (at a fault scarp, the hanging wall's: a fault ending at the scarp reaches the top)
    auto top_at = [&](double x) {
        const int b = std::clamp(static_cast<int>((x - x_lo) / out.bin_width), 0, bins - 1);
        double t = std::numeric_limits<double>::infinity();
        for (int c = std::max(0, b - 2); c <= std::min(bins - 1, b + 2); ++c)
            if (std::isfinite(top[c])) t = std::min(t, top[c]);
        return t;
    };
    for (const Open& t : traces) {
        if ((t.slab.back() - t.slab.front() + 1) * out.slab_height < o.min_height || t.slab.size() < 3) continue;
        CoverFaultTrace c;
        c.x = t.x;
        for (const int s : t.slab) c.y.push_back(slab_y(s));
        c.y_bottom = c.y.front(), c.y_top = c.y.back(), c.x_top = c.x.back();
        c.strain = t.strain;
        dip_of(
            c.x, c.y, [](std::size_t) { return true; }, c.dip_deg, c.sense);
        c.top_depth_m = top_at(c.x_top) - c.y_top;
        FaultSense near_sense;
        dip_of(
            c.x, c.y, [&](std::size_t k) { return top_at(c.x[k]) - c.y[k] <= o.near_surface_depth; },
            c.near_surface_dip_deg, near_sense);
        out.traces.push_back(std::move(c));
    }
    std::stable_sort(out.traces.begin(), out.traces.end(),
                     [](const CoverFaultTrace& a, const CoverFaultTrace& b) { return a.strain > b.strain; });
    return out;
}

}  // namespace stratadem
