#pragma once
// Host-side helpers shared by the physics tests: look particles up by id (the engine reorders
// slots at rebuilds), read pair forces, brute-force neighbour search, least-squares fits, peak
// detection, a bitwise state hash and soft walls for small test boxes.
#include "kernels/bonds.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace stratadem::testing {

//! A frictionless wall segment from (ax, ay) to (bx, by) with a soft normal stiffness (1e4 N/m), for
//! boxes that only keep small test packs in place.
inline WallSegment soft_wall(double ax, double ay, double bx, double by)
{
    WallSegment w;
    w.ax = ax;
    w.ay = ay;
    w.bx = bx;
    w.by = by;
    w.kn = 1.0e4;
    return w;
}

//! Slot of the particle with this id in a host copy, or -1.
inline int slot_of(const HostState& h, std::int64_t id)
{
    for (int i = 0; i < h.n; ++i)
        if (h.id(i) == id) return i;
    return -1;
}

//! Position of every particle indexed by id (ids must be 0..n-1).
struct ById {
    std::vector<double> x, y, vx, vy, fx, fy, r, m;
    std::vector<int> body;
};

inline ById by_id(const HostState& h)
{
    ById b;
    const std::size_t n = static_cast<std::size_t>(h.n);
    b.x.assign(n, NAN);
    b.y = b.vx = b.vy = b.fx = b.fy = b.r = b.m = b.x;
    b.body.assign(n, -2);
    for (int i = 0; i < h.n; ++i) {
        const auto k = static_cast<std::size_t>(h.id(i));
        if (h.id(i) < 0 || k >= n) throw std::runtime_error("by_id: ids are not 0..n-1");
        b.x[k] = h.x(i, 0);
        b.y[k] = h.x(i, 1);
        b.vx[k] = h.v(i, 0);
        b.vy[k] = h.v(i, 1);
        b.fx[k] = h.f(i, 0);
        b.fy[k] = h.f(i, 1);
        b.r[k] = h.radius(i);
        b.m[k] = h.mass(i);
        b.body[k] = h.body(i);
    }
    return b;
}

inline ById by_id(const Engine& e)
{
    return by_id(to_host(e.state()));
}

//! One listed pair, seen from the ids: n from id a to id b, fn compressive-positive, fs along
//! t = (-n_y, n_x) of the force on a. r is the current centre distance, R = r_a + r_b.
struct PairView {
    std::int64_t a = -1, b = -1;
    int pair = -1;  //!< index in the engine's pair arrays
    double r = 0, R = 0;
    double fn = 0, fs = 0;
    double history = 0;    //!< tangential history of the pair (0 without friction), as stored
    bool flipped = false;  //!< true when the engine stores the pair as (b, a)
};

//! Engine::pair_bond() of listed pair p: the index of its intact bond, or -1.
inline int pair_bond_entry(const Engine& e, int p)
{
    auto pb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.pair_bond());
    return pb(p);
}

//! The listed pair between ids a and b (found = false when it is not listed).
inline PairView pair_between(const Engine& e, std::int64_t a, std::int64_t b, bool& found)
{
    found = false;
    PairView pv;
    const auto& nl = e.neighbours();
    const HostState h = to_host(e.state());
    auto pi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_i);
    auto pj = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_j);
    auto fp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.pair_forces());
    for (int p = 0; p < nl.npairs; ++p) {
        const std::int64_t ia = h.id(pi(p)), ib = h.id(pj(p));
        if (!((ia == a && ib == b) || (ia == b && ib == a))) continue;
        found = true;
        pv.a = a;
        pv.b = b;
        pv.pair = p;
        pv.flipped = ia != a;
        const int sa = pv.flipped ? pj(p) : pi(p), sb = pv.flipped ? pi(p) : pj(p);
        const double dx = h.x(sb, 0) - h.x(sa, 0), dy = h.x(sb, 1) - h.x(sa, 1);
        pv.r = std::sqrt(dx * dx + dy * dy);
        pv.R = h.radius(sa) + h.radius(sb);
        const double nx = dx / pv.r, ny = dy / pv.r;
        const double sign = pv.flipped ? -1.0 : 1.0;  // fpair is the force on pair_i
        const double fx = sign * fp(p, 0), fy = sign * fp(p, 1);
        pv.fn = -(fx * nx + fy * ny);
        pv.fs = -fx * ny + fy * nx;
        if (e.tangential_history().data() != nullptr && e.tangential_history().extent(0) > 0) {
            auto hist = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.tangential_history());
            pv.history = hist(p);
        }
        return pv;
    }
    return pv;
}

//! Intact / broken state of the bond between ids a and b: 0 intact, 1 broken, -1 no such bond.
inline int bond_state(const Bonds& bonds, std::int64_t a, std::int64_t b)
{
    if (bonds.count == 0) return -1;
    if (a > b) std::swap(a, b);
    auto ba = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.a);
    auto bb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.b);
    auto br = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds.broken);
    for (int k = 0; k < bonds.count; ++k)
        if (ba(k) == a && bb(k) == b) return br(k);
    return -1;
}

using IdPair = std::pair<std::int64_t, std::int64_t>;

//! The engine's current pair list as sorted (min id, max id) pairs.
inline std::vector<IdPair> listed_id_pairs(const Engine& e)
{
    const auto& nl = e.neighbours();
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.state().id);
    auto pi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_i);
    auto pj = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_j);
    std::vector<IdPair> out;
    out.reserve(static_cast<std::size_t>(nl.npairs));
    for (int p = 0; p < nl.npairs; ++p) {
        const std::int64_t a = id(pi(p)), b = id(pj(p));
        out.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(out.begin(), out.end());
    return out;
}

//! O(N^2) list of the (min id, max id) pairs with d < scale (r_i + r_j) + skin, sorted. The distance
//! test is written as the engine's (squared, same operand order) so ties cannot differ.
inline std::vector<IdPair> brute_force_pairs(const HostState& h, double scale, double skin)
{
    std::vector<IdPair> out;
    for (int i = 0; i < h.n; ++i)
        for (int j = i + 1; j < h.n; ++j) {
            const double dx = h.x(j, 0) - h.x(i, 0), dy = h.x(j, 1) - h.x(i, 1);
            const double cut = scale * (h.radius(i) + h.radius(j)) + skin;
            if (dx * dx + dy * dy < cut * cut) out.emplace_back(std::min(h.id(i), h.id(j)), std::max(h.id(i), h.id(j)));
        }
    std::sort(out.begin(), out.end());
    return out;
}

//! Least-squares line y = a + b x; returns {a, b}.
inline std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y)
{
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        mx += x[k];
        my += y[k];
    }
    mx /= n;
    my /= n;
    double sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sxx += (x[k] - mx) * (x[k] - mx);
        sxy += (x[k] - mx) * (y[k] - my);
    }
    const double b = sxy / sxx;
    return {my - b * mx, b};
}

//! Least-squares affine fit u = t + G X in 2D (G row-major: G[0] = du_x/dX, G[1] = du_x/dY,
//! G[2] = du_y/dX, G[3] = du_y/dY).
struct AffineFit {
    double tx = 0, ty = 0;
    double G[4] = {0, 0, 0, 0};
};

inline AffineFit fit_affine(const std::vector<double>& X, const std::vector<double>& Y, const std::vector<double>& ux,
                            const std::vector<double>& uy)
{
    // centred normal equations for [1, X, Y]; solve the 2x2 system for the gradient
    const double n = static_cast<double>(X.size());
    double mX = 0, mY = 0, mux = 0, muy = 0;
    for (std::size_t k = 0; k < X.size(); ++k) {
        mX += X[k];
        mY += Y[k];
        mux += ux[k];
        muy += uy[k];
    }
    mX /= n;
    mY /= n;
    mux /= n;
    muy /= n;
    double sxx = 0, sxy = 0, syy = 0, bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;
    for (std::size_t k = 0; k < X.size(); ++k) {
        const double dX = X[k] - mX, dY = Y[k] - mY;
        sxx += dX * dX;
        sxy += dX * dY;
        syy += dY * dY;
        bx0 += dX * (ux[k] - mux);
        bx1 += dY * (ux[k] - mux);
        by0 += dX * (uy[k] - muy);
        by1 += dY * (uy[k] - muy);
    }
    const double det = sxx * syy - sxy * sxy;
    AffineFit f;
    f.G[0] = (syy * bx0 - sxy * bx1) / det;
    f.G[1] = (sxx * bx1 - sxy * bx0) / det;
    f.G[2] = (syy * by0 - sxy * by1) / det;
    f.G[3] = (sxx * by1 - sxy * by0) / det;
    f.tx = mux - f.G[0] * mX - f.G[1] * mY;
    f.ty = muy - f.G[2] * mX - f.G[3] * mY;
    return f;
}

//! Local maxima of a uniformly sampled signal s(t_k = t0 + k dt), refined by a parabola through
//! the three samples around each. Returns (time, value) of every strict interior maximum.
inline std::vector<std::pair<double, double>> find_peaks(const std::vector<double>& s, double t0, double dt)
{
    std::vector<std::pair<double, double>> peaks;
    for (std::size_t k = 1; k + 1 < s.size(); ++k) {
        if (!(s[k] > s[k - 1] && s[k] >= s[k + 1])) continue;
        const double a = s[k - 1], b = s[k], c = s[k + 1];
        const double den = a - 2 * b + c;
        const double off = den != 0 ? 0.5 * (a - c) / den : 0.0;  // in samples, |off| <= 0.5
        peaks.emplace_back(t0 + (static_cast<double>(k) + off) * dt, b - 0.25 * (a - c) * off);
    }
    return peaks;
}

//! Times where a sampled signal crosses zero upwards, by linear interpolation.
inline std::vector<double> upward_zero_crossings(const std::vector<double>& s, double t0, double dt)
{
    std::vector<double> t;
    for (std::size_t k = 0; k + 1 < s.size(); ++k)
        if (s[k] < 0 && s[k + 1] >= 0) t.push_back(t0 + (static_cast<double>(k) + s[k] / (s[k] - s[k + 1])) * dt);
    return t;
}

//! FNV-1a 64-bit over raw bytes.
struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, std::size_t n)
    {
        const auto* c = static_cast<const unsigned char*>(p);
        for (std::size_t k = 0; k < n; ++k) {
            h ^= c[k];
            h *= 1099511628211ull;
        }
    }
    template <class T> void value(const T& v) { bytes(&v, sizeof(T)); }
};

//! Bitwise hash of the whole particle state (every array, in id order), the bond list with its
//! flags, and the tangential history keyed by (id, id) pairs.
inline std::uint64_t hash_engine_state(const Engine& e)
{
    const HostState h = to_host(e.state());
    std::vector<int> order(static_cast<std::size_t>(h.n));
    for (int i = 0; i < h.n; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return h.id(a) < h.id(b); });
    Hasher hs;
    hs.value(h.n);
    for (int i : order) {
        hs.value(h.id(i));
        hs.value(h.x(i, 0));
        hs.value(h.x(i, 1));
        hs.value(h.v(i, 0));
        hs.value(h.v(i, 1));
        hs.value(h.f(i, 0));
        hs.value(h.f(i, 1));
        hs.value(h.radius(i));
        hs.value(h.mass(i));
        hs.value(h.inv_mass(i));
        hs.value(h.material(i));
        hs.value(h.layer(i));
        hs.value(h.package(i));
        hs.value(h.body(i));
    }
    const Bonds& b = e.bonds();
    hs.value(b.count);
    if (b.count > 0) {
        auto ba = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.a);
        auto bb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.b);
        auto br = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.broken);
        for (int k = 0; k < b.count; ++k) {
            hs.value(ba(k));
            hs.value(bb(k));
            hs.value(br(k));
        }
    }
    const auto& hist = e.tangential_history();
    if (hist.data() != nullptr && hist.extent(0) > 0) {
        const auto& nl = e.neighbours();
        auto hh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hist);
        auto pi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_i);
        auto pj = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.pair_j);
        std::vector<std::pair<IdPair, double>> entries;
        for (int p = 0; p < nl.npairs; ++p) {
            const std::int64_t a = h.id(pi(p)), c = h.id(pj(p));
            entries.push_back({{std::min(a, c), std::max(a, c)}, hh(p)});
        }
        std::sort(entries.begin(), entries.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
        for (const auto& en : entries) {
            hs.value(en.first.first);
            hs.value(en.first.second);
            hs.value(en.second);
        }
    }
    return hs.h;
}

//! Sum of wall_reaction over a set of walls.
inline void wall_reaction_sum(const Engine& e, const std::vector<int>& walls, double& fx, double& fy)
{
    fx = fy = 0;
    for (int w : walls) {
        double a = 0, b = 0;
        wall_reaction(e.state(), e.wall_view(), w, a, b);
        fx += a;
        fy += b;
    }
}

}  // namespace stratadem::testing
