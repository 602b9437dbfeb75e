#include "kernels/neighbour_list.hpp"

#include <Kokkos_Sort.hpp>

namespace stratadem {
namespace {

struct Bounds {
    double x0, y0, x1, y1, rmax;
};

//! Minimum (Max = false) or maximum of fn(i) over 0 <= i < n; exact, so order-independent.
template <bool Max, class Fn> double extreme(const char* label, int n, Fn fn)
{
    double result = 0;
    if constexpr (Max)
        Kokkos::parallel_reduce(
            label, RangePolicy(0, n), KOKKOS_LAMBDA(int i, double& m) { m = fn(i) > m ? fn(i) : m; },
            Kokkos::Max<double>(result));
    else
        Kokkos::parallel_reduce(
            label, RangePolicy(0, n), KOKKOS_LAMBDA(int i, double& m) { m = fn(i) < m ? fn(i) : m; },
            Kokkos::Min<double>(result));
    return result;
}

Bounds bounds_of(const State& s)
{
    auto x = s.x;
    auto r = s.radius;
    const int n = s.n;
    return {extreme<false>(
                "dem::neigh::xmin", n, KOKKOS_LAMBDA(int i) { return x(i, 0); }),
            extreme<false>(
                "dem::neigh::ymin", n, KOKKOS_LAMBDA(int i) { return x(i, 1); }),
            extreme<true>(
                "dem::neigh::xmax", n, KOKKOS_LAMBDA(int i) { return x(i, 0); }),
            extreme<true>(
                "dem::neigh::ymax", n, KOKKOS_LAMBDA(int i) { return x(i, 1); }),
            extreme<true>(
                "dem::neigh::rmax", n, KOKKOS_LAMBDA(int i) { return r(i); })};
}

//! A uniform grid of square cells covering the particle centres.
struct Grid {
    double x0 = 0, y0 = 0, cell = 1;
    int nx = 1, ny = 1;
    KOKKOS_INLINE_FUNCTION int cx(double x) const
    {
        int c = static_cast<int>((x - x0) / cell);
        return c < 0 ? 0 : (c >= nx ? nx - 1 : c);
    }
    KOKKOS_INLINE_FUNCTION int cy(double y) const
    {
        int c = static_cast<int>((y - y0) / cell);
        return c < 0 ? 0 : (c >= ny ? ny - 1 : c);
    }
};

Grid make_grid(const Bounds& b, double cell)
{
    Grid g;
    g.cell = cell;
    g.x0 = b.x0;
    g.y0 = b.y0;
    g.nx = static_cast<int>((b.x1 - b.x0) / cell) + 1;
    g.ny = static_cast<int>((b.y1 - b.y0) / cell) + 1;
    return g;
}

//! Particle slots sorted by (cell, slot); cell_start(c) = first sorted position in cell c.
struct Binning {
    View1<int> order;
    View1<int> cell_start;  // nx*ny + 1
};

//! The order lies in order_buffer, everything else in ws.
Binning bin_particles(const State& s, const Grid& g, NeighbourWorkspace& ws, View1<int>& order_buffer)
{
    const int n = s.n;
    auto x = s.x;
    const auto key = leading(ws.key, n, "dem::neigh::key");
    Kokkos::parallel_for(
        "dem::neigh::key", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            const std::int64_t c = static_cast<std::int64_t>(g.cy(x(i, 1))) * g.nx + g.cx(x(i, 0));
            key(i) = c * n + i;  // unique keys: the sorted order is deterministic
        });
    Kokkos::sort(key);
    Binning b;
    b.order = leading(order_buffer, n, "dem::neigh::order");
    const auto cell_of = leading(ws.cell_of, n, "dem::neigh::cell_of");
    auto order = b.order;
    Kokkos::parallel_for(
        "dem::neigh::order", RangePolicy(0, n), KOKKOS_LAMBDA(int k) {
            order(k) = static_cast<int>(key(k) % n);
            cell_of(k) = static_cast<int>(key(k) / n);
        });
    const int ncell = g.nx * g.ny;
    b.cell_start = leading(ws.cell_start, ncell + 1, "dem::neigh::cell_start");
    auto start = b.cell_start;
    Kokkos::parallel_for(
        "dem::neigh::cell_start", RangePolicy(0, ncell + 1), KOKKOS_LAMBDA(int c) {
            int lo = 0, hi = n;  // first k with cell_of(k) >= c
            while (lo < hi) {
                const int mid = (lo + hi) / 2;
                if (cell_of(mid) < c)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            start(c) = lo;
        });
    return b;
}

//! Visit every candidate j of particle i within the 3x3 cells and the pair cutoff.
template <class Fn>
KOKKOS_INLINE_FUNCTION void for_each_candidate(int i, const VecView& x, const View1<double>& r, const Grid& g,
                                               const View1<int>& order, const View1<int>& start, double scale,
                                               double skin, Fn&& fn)
{
    const int cx = g.cx(x(i, 0)), cy = g.cy(x(i, 1));
    for (int yy = cy - 1; yy <= cy + 1; ++yy) {
        if (yy < 0 || yy >= g.ny) continue;
        const int xlo = cx > 0 ? cx - 1 : 0, xhi = cx + 1 < g.nx ? cx + 1 : g.nx - 1;
        // the cells xlo..xhi of one row are contiguous in the sorted order
        for (int k = start(yy * g.nx + xlo); k < start(yy * g.nx + xhi + 1); ++k) {
            const int j = order(k);
            if (j == i) continue;
            const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
            const double cut = scale * (r(i) + r(j)) + skin;
            if (dx * dx + dy * dy < cut * cut) fn(j);
        }
    }
}

int exclusive_scan(const View1<int>& count, const View1<int>& offset, int n)
{
    int total = 0;
    Kokkos::parallel_scan(
        "dem::scan", RangePolicy(0, n),
        KOKKOS_LAMBDA(int i, int& sum, bool final) {
            if (final) offset(i) = sum;
            sum += count(i);
            if (final && i == n - 1) offset(n) = sum;
        },
        total);
    if (n == 0) Kokkos::deep_copy(Kokkos::subview(offset, 0), 0);
    return total;
}

//! Position of value in the sorted range [lo, hi) of a, or -1.
KOKKOS_INLINE_FUNCTION int find_sorted(const View1<int>& a, int lo, int hi, int value)
{
    const int end = hi;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (a(mid) < value)
            lo = mid + 1;
        else
            hi = mid;
    }
    return (lo < end && a(lo) == value) ? lo : -1;
}

}  // namespace

double cell_size(const State& s, double skin, double cutoff_scale)
{
    return 2.0 * bounds_of(s).rmax * cutoff_scale + skin;
}

void build_neighbour_list(const State& s, double skin, double scale, NeighbourList& nl, NeighbourWorkspace& ws)
{
    Kokkos::Profiling::pushRegion("dem::neigh::build");
    const int n = s.n;
    const Bounds bb = bounds_of(s);
    const Grid g = make_grid(bb, 2.0 * bb.rmax * scale + skin);
    const Binning bins = bin_particles(s, g, ws, ws.order);
    NeighbourArrays& out = ws.lists[ws.next];
    ws.next = 1 - ws.next;
    auto x = s.x;
    auto r = s.radius;
    auto order = bins.order;
    auto start = bins.cell_start;

    // 1. count, scan, fill the full list; sort each row by partner slot
    const auto count = leading(ws.count, n, "dem::neigh::count");
    Kokkos::parallel_for(
        "dem::neigh::count", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            int c = 0;
            for_each_candidate(i, x, r, g, order, start, scale, skin, [&](int) { ++c; });
            count(i) = c;
        });
    const auto row = leading(out.row_offset, n + 1, "dem::neigh::row_offset");
    const int nnz = exclusive_scan(count, row, n);
    const auto nb = leading(out.neighbour, nnz, "dem::neigh::neighbour");
    const auto upper = leading(out.upper_start, n, "dem::neigh::upper_start");
    Kokkos::parallel_for(
        "dem::neigh::fill", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            int k = row(i);
            for_each_candidate(i, x, r, g, order, start, scale, skin, [&](int j) { nb(k++) = j; });
            for (int a = row(i) + 1; a < row(i + 1); ++a) {  // insertion sort: rows are short
                const int v = nb(a);
                int b = a - 1;
                while (b >= row(i) && nb(b) > v) {
                    nb(b + 1) = nb(b);
                    --b;
                }
                nb(b + 1) = v;
            }
            int u = row(i);
            while (u < row(i + 1) && nb(u) < i) ++u;
            upper(i) = u;
            count(i) = row(i + 1) - u;  // reuse: pairs owned by i
        });

    // 2. half list of pairs (i < j) and the signed slot -> pair map
    const auto pair_offset = leading(ws.pair_offset, n + 1, "dem::neigh::pair_offset");
    const int npairs = exclusive_scan(count, pair_offset, n);
    const auto pi = leading(out.pair_i, npairs, "dem::neigh::pair_i");
    const auto pj = leading(out.pair_j, npairs, "dem::neigh::pair_j");
    const auto slot_pair = leading(out.slot_pair, nnz, "dem::neigh::slot_pair");
    Kokkos::parallel_for(
        "dem::neigh::pairs", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            for (int k = upper(i); k < row(i + 1); ++k) {
                const int p = pair_offset(i) + (k - upper(i));
                pi(p) = i;
                pj(p) = nb(k);
                slot_pair(k) = p;
            }
            for (int k = row(i); k < upper(i); ++k) {
                const int j = nb(k);
                const int q = find_sorted(nb, upper(j), row(j + 1), i);  // the list is symmetric
                slot_pair(k) = ~(pair_offset(j) + (q - upper(j)));
            }
        });

    nl.n = n;
    nl.nnz = nnz;
    nl.npairs = npairs;
    nl.skin = skin;
    nl.cutoff_scale = scale;
    nl.cell = g.cell;
    nl.row_offset = row;
    nl.upper_start = upper;
    nl.neighbour = nb;
    nl.slot_pair = slot_pair;
    nl.pair_i = pi;
    nl.pair_j = pj;
    nl.x_at_build = leading(out.x_at_build, n, "dem::neigh::x_at_build");
    Kokkos::deep_copy(nl.x_at_build, s.x);
    Kokkos::Profiling::popRegion();
}

void build_neighbour_list(const State& s, double skin, double scale, NeighbourList& nl)
{
    NeighbourWorkspace ws;
    build_neighbour_list(s, skin, scale, nl, ws);
}

namespace {
template <class V> void permute_view(V& view, const View1<int>& perm)
{
    V out(view.label(), view.extent(0));
    if constexpr (V::rank == 1) {
        Kokkos::parallel_for(
            "dem::reorder::permute", RangePolicy(0, static_cast<int>(view.extent(0))),
            KOKKOS_LAMBDA(int k) { out(k) = view(perm(k)); });
    } else {
        Kokkos::parallel_for(
            "dem::reorder::permute", RangePolicy(0, static_cast<int>(view.extent(0))), KOKKOS_LAMBDA(int k) {
                out(k, 0) = view(perm(k), 0);
                out(k, 1) = view(perm(k), 1);
            });
    }
    view = out;
}
}  // namespace

View1<int> reorder_by_cell(State& s, double cell, NeighbourWorkspace& ws)
{
    const Grid g = make_grid(bounds_of(s), cell);
    const Binning bins = bin_particles(s, g, ws, ws.perm);  // perm outlives the next build
    for_each_array(s, [&](auto& view, const char*) { permute_view(view, bins.order); });
    return bins.order;
}

View1<int> reorder_by_cell(State& s, double cell)
{
    NeighbourWorkspace ws;
    return reorder_by_cell(s, cell, ws);
}

View1<int> match_old_pairs(const NeighbourList& old_nl, const NeighbourList& nl, const View1<int>& perm)
{
    NeighbourWorkspace ws;
    return match_old_pairs(old_nl, nl, perm, ws);
}

void remap_pair_values(const View1<int>& match, const View1<double>& old_values, const View1<double>& values)
{
    Kokkos::parallel_for(
        "dem::rebuild::remap_history", RangePolicy(0, static_cast<int>(values.extent(0))),
        KOKKOS_LAMBDA(int p) { values(p) = match(p) >= 0 ? old_values(match(p)) : 0.0; });
}

View1<int> match_old_pairs(const NeighbourList& old_nl, const NeighbourList& nl, const View1<int>& perm,
                           NeighbourWorkspace& ws)
{
    const auto match = leading(ws.match, nl.npairs, "dem::neigh::match");
    if (old_nl.npairs == 0) {
        Kokkos::deep_copy(match, -1);
        return match;
    }
    const bool identity = perm.data() == nullptr;
    const int old_n = old_nl.n;
    auto pi = nl.pair_i, pj = nl.pair_j;
    auto orow = old_nl.row_offset, oup = old_nl.upper_start, onb = old_nl.neighbour;
    auto oslot = old_nl.slot_pair;
    Kokkos::parallel_for(
        "dem::neigh::match", RangePolicy(0, nl.npairs), KOKKOS_LAMBDA(int p) {
            int a = identity ? pi(p) : perm(pi(p));
            int b = identity ? pj(p) : perm(pj(p));
            match(p) = -1;
            if (a >= old_n || b >= old_n) return;
            if (a > b) {
                const int t = a;
                a = b;
                b = t;
            }
            const int k = find_sorted(onb, oup(a), orow(a + 1), b);
            if (k >= 0) match(p) = oslot(k);  // an upper entry: the old pair index itself
        });
    return match;
}

}  // namespace stratadem
