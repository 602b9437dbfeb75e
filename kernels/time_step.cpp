#include "kernels/time_step.hpp"

#include "kernels/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace stratadem {

std::string describe(const CriticalStep& c)
{
    std::ostringstream os;
    if (c.estimate == StepEstimate::local)
        os << "local estimate: particle id " << c.id << " with " << c.partners << " stiff partners";
    else
        os << "k_max = " << c.k_max << " N/m, m_min = " << c.m_min << " kg, coordination " << c.coordination;
    return os.str();
}

namespace {

//! The stiff partners of particle i, read inside kernels (shallow copies of the input's Views).
struct StiffnessRows {
    VecView x;
    View1<double> radius, inv_mass;
    View1<int> material, body, row, nb, slot_pair, pair_bond, bond_broken;
    View1<PairRule> rules;
    View1<WallSegment> walls;
    int nmat = 1, nwalls = 0;
    bool bonded = false;
    double reach = 0;

    explicit StiffnessRows(const StiffnessInput& in)
        : x(in.s.x), radius(in.s.radius), inv_mass(in.s.inv_mass), material(in.s.material), body(in.s.body),
          row(in.nl.row_offset), nb(in.nl.neighbour), slot_pair(in.nl.slot_pair), pair_bond(in.pair_bond),
          bond_broken(in.bond_broken), rules(in.rules), walls(in.walls), nmat(in.nmat), nwalls(in.nwalls),
          bonded(in.pair_bond.data() != nullptr), reach(in.reach)
    {
    }

    //! Entry k of row i: false when the pair can carry no force before the next rebuild (no intact
    //! bond, gap >= reach). Else the unit vector n from i to j, the rule and the geometric term |r - R| / r.
    KOKKOS_INLINE_FUNCTION bool pair(int i, int k, int& j, double& nx, double& ny, PairRule& rule, double& geo) const
    {
        j = nb(k);
        const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
        const double r = dem_sqrt(dx * dx + dy * dy);
        const double R = radius(i) + radius(j);
        bool active = r < R + reach;
        if (bonded && !active) {
            const int b = pair_bond(slot_pair_index(slot_pair(k)));
            active = b >= 0 && !bond_broken(b);
        }
        if (!active || !(r > 0)) return false;
        nx = dx / r;
        ny = dy / r;
        rule = rules(material(i) * nmat + material(j));
        const double g = r > R ? r - R : R - r;
        geo = g < r ? g / r : 1.0;  // at most kn: |r - R| >= r only for centres closer than their radii
        return true;
    }

    //! Wall w against particle i: false when farther than r + reach. Else the unit normal from the
    //! wall to the centre, the wall's kn and the geometric term |r - d| / d (0 when d = 0).
    KOKKOS_INLINE_FUNCTION bool wall(int i, int w, double& nx, double& ny, double& kn, double& geo) const
    {
        const WallSegment& s = walls(w);
        const double ex = s.bx - s.ax, ey = s.by - s.ay;
        const double qx = x(i, 0) - s.ax, qy = x(i, 1) - s.ay;
        const double len2 = ex * ex + ey * ey;
        double t = len2 > 0 ? (qx * ex + qy * ey) / len2 : 0.0;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        const double dx = qx - t * ex, dy = qy - t * ey;
        const double d = dem_sqrt(dx * dx + dy * dy);
        const double reach_i = radius(i) + reach;
        if (!(d < reach_i)) return false;
        const double len = dem_sqrt(len2);
        nx = d > 0 ? dx / d : (len > 0 ? -ey / len : 1.0);
        ny = d > 0 ? dy / d : (len > 0 ? ex / len : 0.0);
        kn = s.kn;
        // the normal of a straight segment does not turn: geometric stiffness only at an end point
        // (a point contact), at most kn (a centre on the end point has no finite linearisation)
        const double g = t > 0.0 && t < 1.0 ? 0.0 : (radius(i) > d ? radius(i) - d : d - radius(i));
        geo = g < d ? g / d : 1.0;
        return true;
    }
};

KOKKOS_INLINE_FUNCTION double block_norm(double kn, double ks, double geo)
{
    const double t = ks + kn * geo;
    return kn > t ? kn : t;
}

}  // namespace

int max_coordination(const State& s, const NeighbourList& nl, const View1<int>& pair_bond,
                     const View1<int>& bond_broken, const View1<WallSegment>& walls, int nwalls)
{
    const auto x = s.x;
    const auto r = s.radius;
    const auto row = nl.row_offset;
    const auto nb = nl.neighbour;
    const auto slot_pair = nl.slot_pair;
    const bool bonded = pair_bond.data() != nullptr;
    int zmax = 0;
    Kokkos::parallel_reduce(
        "dem::dt::coordination", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, int& m) {
            int z = 0;
            for (int k = row(i); k < row(i + 1); ++k) {
                const int j = nb(k);
                const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
                const double R = r(i) + r(j);
                bool active = dx * dx + dy * dy < R * R;
                if (bonded && !active) {
                    const int sp = slot_pair(k);
                    const int b = pair_bond(slot_pair_index(sp));
                    active = b >= 0 && !bond_broken(b);
                }
                z += active ? 1 : 0;
            }
            for (int w = 0; w < nwalls; ++w) {
                double fx = 0, fy = 0;
                walls(w).add_force(x(i, 0), x(i, 1), r(i), fx, fy);
                z += (fx != 0 || fy != 0) ? 1 : 0;
            }
            m = z > m ? z : m;
        },
        Kokkos::Max<int>(zmax));
    return zmax;
}

CriticalStep critical_step(const State& s, int measured, int min_coordination, const std::vector<PairRule>& rules,
                           const std::vector<WallSegment>& walls)
{
    CriticalStep c;
    for (const auto& r : rules) c.k_max = std::max(c.k_max, r.kn + r.ks);
    for (const auto& w : walls) c.k_max = std::max(c.k_max, w.kn);
    const auto m = s.mass;
    const auto body = s.body;
    double m_min = std::numeric_limits<double>::max();
    Kokkos::parallel_reduce(
        "dem::dt::m_min", RangePolicy(0, s.n),
        KOKKOS_LAMBDA(int i, double& v) {
            if (body(i) < 0 && m(i) < v) v = m(i);
        },
        Kokkos::Min<double>(m_min));
    c.m_min = m_min;
    c.measured = measured;
    c.coordination = std::max({measured, min_coordination, 1});
    c.dt = 2.0 / std::sqrt(2.0 * c.coordination * c.k_max / c.m_min);
    return c;
}

CriticalStep local_critical_step(const StiffnessInput& in)
{
    const StiffnessRows rows(in);
    const int n = in.s.n;
    View1<double> bound("dem::dt::local_row", n);
    View1<int> partners("dem::dt::local_partners", n);
    Kokkos::parallel_for(
        "dem::dt::local_rows", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            double diag = 0, off = 0;
            int z = 0;
            if (rows.body(i) < 0) {
                const double im = rows.inv_mass(i);
                for (int k = rows.row(i); k < rows.row(i + 1); ++k) {
                    int j = 0;
                    double nx = 0, ny = 0, geo = 0;
                    PairRule rule;
                    if (!rows.pair(i, k, j, nx, ny, rule, geo)) continue;
                    const double kij = block_norm(rule.kn, rule.ks, geo);
                    diag += kij;
                    if (rows.body(j) < 0) off += kij * dem_sqrt(im * rows.inv_mass(j));
                    ++z;
                }
                for (int w = 0; w < rows.nwalls; ++w) {
                    double nx = 0, ny = 0, kn = 0, geo = 0;
                    if (!rows.wall(i, w, nx, ny, kn, geo)) continue;
                    diag += kn;  // geo <= 1: the block's norm is kn
                    ++z;
                }
                diag *= im;
            }
            bound(i) = diag + off;
            partners(i) = z;
        });
    double lambda = 0;
    Kokkos::parallel_reduce(
        "dem::dt::local_max", RangePolicy(0, n), KOKKOS_LAMBDA(int i, double& m) { m = bound(i) > m ? bound(i) : m; },
        Kokkos::Max<double>(lambda));
    const auto id = in.s.id;
    std::int64_t who = std::numeric_limits<std::int64_t>::max();
    Kokkos::parallel_reduce(
        "dem::dt::local_argmax", RangePolicy(0, n),
        KOKKOS_LAMBDA(int i, std::int64_t& m) {
            if (bound(i) == lambda && id(i) < m) m = id(i);
        },
        Kokkos::Min<std::int64_t>(who));
    int z = 0;
    Kokkos::parallel_reduce(
        "dem::dt::local_partners_of", RangePolicy(0, n),
        KOKKOS_LAMBDA(int i, int& m) {
            if (id(i) == who && partners(i) > m) m = partners(i);
        },
        Kokkos::Max<int>(z));
    CriticalStep c;
    c.estimate = StepEstimate::local;
    c.lambda = lambda;
    c.dt = lambda > 0 ? 2.0 / std::sqrt(lambda) : std::numeric_limits<double>::infinity();
    c.id = lambda > 0 ? who : -1;
    c.partners = z;
    return c;
}

double stiffness_eigenvalue(const StiffnessInput& in, int iterations)
{
    const StiffnessRows rows(in);
    const int n = in.s.n;
    VecView y("dem::dt::power_y", n), z("dem::dt::power_z", n);
    const auto id = in.s.id;
    // a fixed start with every mode in it: a hash of the id, in [-1, 1], zero for kinematic particles
    Kokkos::parallel_for(
        "dem::dt::power_start", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
            std::uint64_t h = static_cast<std::uint64_t>(id(i)) * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL;
            for (int c = 0; c < 2; ++c) {
                h ^= h >> 31;
                h *= 0xbf58476d1ce4e5b9ULL;
                h ^= h >> 29;
                y(i, c) = rows.body(i) < 0 ? static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0 : 0.0;
            }
        });
    double lambda = 0;
    for (int it = 0; it < iterations; ++it) {
        // z = M^-1/2 K M^-1/2 y: u = M^-1/2 y is the displacement (0 for kinematic particles)
        Kokkos::parallel_for(
            "dem::dt::power_apply", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
                double fx = 0, fy = 0;
                if (rows.body(i) < 0) {
                    const double si = dem_sqrt(rows.inv_mass(i));
                    const double uix = si * y(i, 0), uiy = si * y(i, 1);
                    for (int k = rows.row(i); k < rows.row(i + 1); ++k) {
                        int j = 0;
                        double nx = 0, ny = 0, geo = 0;
                        PairRule rule;
                        if (!rows.pair(i, k, j, nx, ny, rule, geo)) continue;
                        const double sj = rows.body(j) < 0 ? dem_sqrt(rows.inv_mass(j)) : 0.0;
                        const double ux = uix - sj * y(j, 0), uy = uiy - sj * y(j, 1);
                        const double un = ux * nx + uy * ny, ut = -ux * ny + uy * nx;
                        fx += rule.kn * un * nx - rule.ks * ut * ny;
                        fy += rule.kn * un * ny + rule.ks * ut * nx;
                    }
                    for (int w = 0; w < rows.nwalls; ++w) {
                        double nx = 0, ny = 0, kn = 0, geo = 0;
                        if (!rows.wall(i, w, nx, ny, kn, geo)) continue;
                        const double un = uix * nx + uiy * ny;
                        fx += kn * un * nx;
                        fy += kn * un * ny;
                    }
                    fx *= si;
                    fy *= si;
                }
                z(i, 0) = fx;
                z(i, 1) = fy;
            });
        const double yy = deterministic_sum(
            "dem::dt::power_yy", n, KOKKOS_LAMBDA(int i) { return y(i, 0) * y(i, 0) + y(i, 1) * y(i, 1); });
        const double yz = deterministic_sum(
            "dem::dt::power_yz", n, KOKKOS_LAMBDA(int i) { return y(i, 0) * z(i, 0) + y(i, 1) * z(i, 1); });
        const double zz = deterministic_sum(
            "dem::dt::power_zz", n, KOKKOS_LAMBDA(int i) { return z(i, 0) * z(i, 0) + z(i, 1) * z(i, 1); });
        if (!(yy > 0) || !(zz > 0)) return 0.0;
        lambda = yz / yy;
        const double scale = 1.0 / std::sqrt(zz);
        Kokkos::parallel_for(
            "dem::dt::power_next", RangePolicy(0, n), KOKKOS_LAMBDA(int i) {
                y(i, 0) = z(i, 0) * scale;
                y(i, 1) = z(i, 1) * scale;
            });
    }
    return lambda;
}

}  // namespace stratadem
