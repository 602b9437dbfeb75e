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

//! The section's cells (bins x slabs) with their smoothed γ, and the cover's top of each bin column.
struct CellGrid {
    double x_lo = 0, y_lo = 0, bin_width = 0, slab_height = 0;
    int bins = 0, slabs = 0;
    std::vector<double> gamma;  //!< per cell (slab-major); NaN: no element of its own
    std::vector<double> top;    //!< per bin: the highest element edge (-inf: none)

    double at(int s, int b) const { return gamma[static_cast<std::size_t>(s) * bins + b]; }
    double bin_x(int b) const { return x_lo + (b + 0.5) * bin_width; }
    double slab_y(int s) const { return y_lo + (s + 0.5) * slab_height; }
    //! The cover's top at x: the lowest of the highest element edges of the bins within 2 of x's that have
    //! elements (at a fault scarp, the hanging wall's: a fault ending at the scarp reaches the top).
    double top_at(double x) const
    {
        const int b = std::clamp(static_cast<int>((x - x_lo) / bin_width), 0, bins - 1);
        double t = std::numeric_limits<double>::infinity();
        for (int c = std::max(0, b - 2); c <= std::min(bins - 1, b + 2); ++c)
            if (std::isfinite(top[c])) t = std::min(t, top[c]);
        return t;
    }
};

//! The cells of `f`: a cell's γ is the mean over the elements of it and its 8 neighbours.
CellGrid strain_cells(const StrainField& f, const CoverFaultOptions& o)
{
    CellGrid g;
    const int n = static_cast<int>(f.id.size());
    double rsum = 0, x_hi = -std::numeric_limits<double>::infinity(), y_hi = x_hi;
    g.x_lo = g.y_lo = std::numeric_limits<double>::infinity();
    for (int a = 0; a < n; ++a) {
        rsum += f.r[a];
        g.x_lo = std::min(g.x_lo, f.x[a]), x_hi = std::max(x_hi, f.x[a]);
        g.y_lo = std::min(g.y_lo, f.y[a]), y_hi = std::max(y_hi, f.y[a]);
    }
    g.bin_width = o.bin_width > 0 ? o.bin_width : std::max(25.0, rsum / n);
    g.slab_height = o.slab_height > 0 ? o.slab_height : 2.0 * g.bin_width;
    g.bins = static_cast<int>((x_hi - g.x_lo) / g.bin_width) + 1;
    g.slabs = static_cast<int>((y_hi - g.y_lo) / g.slab_height) + 1;
    const std::size_t cells = static_cast<std::size_t>(g.bins) * g.slabs;
    std::vector<double> gsum(cells, 0.0);
    std::vector<int> count(cells, 0);
    g.top.assign(g.bins, -std::numeric_limits<double>::infinity());
    for (int a = 0; a < n; ++a) {
        const int b = static_cast<int>((f.x[a] - g.x_lo) / g.bin_width);
        const int s = static_cast<int>((f.y[a] - g.y_lo) / g.slab_height);
        g.top[b] = std::max(g.top[b], f.y[a] + f.r[a]);
        if (!std::isfinite(f.gamma[a])) continue;
        gsum[static_cast<std::size_t>(s) * g.bins + b] += f.gamma[a];
        ++count[static_cast<std::size_t>(s) * g.bins + b];
    }
    g.gamma.assign(cells, metrics_nan);
    for (int s = 0; s < g.slabs; ++s)
        for (int b = 0; b < g.bins; ++b) {
            if (count[static_cast<std::size_t>(s) * g.bins + b] == 0) continue;
            double sum = 0;
            int c = 0;
            for (int t = std::max(0, s - 1); t <= std::min(g.slabs - 1, s + 1); ++t)
                for (int u = std::max(0, b - 1); u <= std::min(g.bins - 1, b + 1); ++u)
                    sum += gsum[static_cast<std::size_t>(t) * g.bins + u],
                        c += count[static_cast<std::size_t>(t) * g.bins + u];
            g.gamma[static_cast<std::size_t>(s) * g.bins + b] = sum / c;
        }
    return g;
}

//! The runs of each slab: its cells above `threshold`, gaps of up to two cells bridged; a run wider than
//! `max_width` is counted in `wide` and left out.
std::vector<std::vector<StrainedRun>> strained_runs(const CellGrid& g, double threshold, double max_width, int& wide)
{
    auto strained = [&](int s, int b) { return b < g.bins && g.at(s, b) > threshold; };
    std::vector<std::vector<StrainedRun>> runs(g.slabs);
    for (int s = 0; s < g.slabs; ++s)
        for (int b = 0; b < g.bins;) {
            if (!strained(s, b)) {
                ++b;
                continue;
            }
            int last = b;
            double gx = 0, gs = 0;
            for (int c = b; c < g.bins && (strained(s, c) || strained(s, c + 1) || strained(s, c + 2)); ++c)
                if (strained(s, c)) gx += g.at(s, c) * g.bin_x(c), gs += g.at(s, c), last = c;
            if ((last - b + 1) * g.bin_width > max_width)
                ++wide;
            else
                runs[s].push_back({gx / gs, gs * g.bin_width});
            b = last + 1;
        }
    return runs;
}

//! A trace: the slabs it crosses from the bottom up, its run's centre in each, the strain it carries.
struct OpenTrace {
    std::vector<int> slab;
    std::vector<double> x;
    double strain = 0.0;
};

//! The runs linked upward slab by slab: in each slab every (trace, run) pair within reach (the trace ended at
//! most max_gap_slabs below, the step steeper than min_dip_deg) in order of |dx|, each trace and run once; a
//! run that joins none starts a trace.
std::vector<OpenTrace> linked_traces(const std::vector<std::vector<StrainedRun>>& runs, double slab_height,
                                     const CoverFaultOptions& o)
{
    std::vector<OpenTrace> traces;
    const double reach_per_slab = slab_height / std::tan(o.min_dip_deg * kPi / 180.0);
    for (int s = 0; s < static_cast<int>(runs.size()); ++s) {
        std::vector<std::tuple<double, int, int>> pairs;  // (|dx|, trace, run)
        for (int t = 0; t < static_cast<int>(traces.size()); ++t) {
            const int gap = s - traces[t].slab.back();
            if (gap < 1 || gap > 1 + o.max_gap_slabs) continue;
            for (int k = 0; k < static_cast<int>(runs[s].size()); ++k) {
                const double dx = std::fabs(runs[s][k].x - traces[t].x.back());
                if (dx <= gap * reach_per_slab) pairs.emplace_back(dx, t, k);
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
    return traces;
}

}  // namespace

const char* fault_sense_name(FaultSense s)
{
    return s == FaultSense::synthetic ? "synthetic" : "antithetic";
}

void check_cover_fault_options(const CoverFaultOptions& o)
{
    if (!(o.gamma_min >= 0) || !(o.median_factor >= 0) || !(o.min_dip_deg > 0 && o.min_dip_deg < 90) ||
        o.max_gap_slabs < 0 || !(o.max_run_width > 0) || !(o.min_height >= 0) || !(o.near_surface_depth > 0))
        throw std::invalid_argument(
            "cover faults: gamma_min and median_factor must be >= 0, min_dip_deg in (0, 90), "
            "max_gap_slabs >= 0, max_run_width > 0 m, min_height >= 0 m, near_surface_depth > 0 m");
}

CoverFaults cover_fault_traces(const StrainField& f, const CoverFaultOptions& o)
{
    check_cover_fault_options(o);
    CoverFaults out;
    if (f.id.empty()) return out;
    const CellGrid grid = strain_cells(f, o);
    out.bin_width = grid.bin_width;
    out.slab_height = grid.slab_height;
    out.max_run_width = o.max_run_width;
    out.threshold = std::max(o.gamma_min, o.median_factor * median_of(f.gamma));
    if (!std::isfinite(out.threshold)) out.threshold = o.gamma_min;
    const std::vector<std::vector<StrainedRun>> runs =
        strained_runs(grid, out.threshold, o.max_run_width, out.wide_runs);
    for (const OpenTrace& t : linked_traces(runs, grid.slab_height, o)) {
        if ((t.slab.back() - t.slab.front() + 1) * grid.slab_height < o.min_height || t.slab.size() < 3) continue;
        CoverFaultTrace c;
        c.x = t.x;
        for (const int s : t.slab) c.y.push_back(grid.slab_y(s));
        c.y_bottom = c.y.front(), c.y_top = c.y.back(), c.x_top = c.x.back();
        c.strain = t.strain;
        dip_of(
            c.x, c.y, [](std::size_t) { return true; }, c.dip_deg, c.sense);
        c.top_depth_m = grid.top_at(c.x_top) - c.y_top;
        FaultSense near_sense;
        dip_of(
            c.x, c.y, [&](std::size_t k) { return grid.top_at(c.x[k]) - c.y[k] <= o.near_surface_depth; },
            c.near_surface_dip_deg, near_sense);
        out.traces.push_back(std::move(c));
    }
    std::stable_sort(out.traces.begin(), out.traces.end(),
                     [](const CoverFaultTrace& a, const CoverFaultTrace& b) { return a.strain > b.strain; });
    return out;
}

}  // namespace stratadem
