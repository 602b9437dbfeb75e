#pragma once
//! \file forces.hpp  Force kernels: a flat loop over pairs writing one force per pair (the pair owns
//! its bond flag and tangential history), then a per-particle gather in a fixed order plus walls
//! and gravity. No atomics: every kernel writes only what its own index owns.
#include "kernels/contact_law.hpp"
#include "kernels/neighbour_list.hpp"

#include <type_traits>

namespace stratadem {

//! Everything the pair kernel reads and writes (Views are shallow handles).
struct PairForceData {
    VecView x, v;
    View1<double> radius;
    View1<int> material;
    View1<int> pair_i, pair_j;
    View1<PairRule> rules;
    int nmat = 1;
    View1<int> pair_bond;    //!< bond index of a pair or -1 (Bonded only)
    View1<int> bond_broken;  //!< per bond (Bonded only)
    View1<double> history;   //!< tangential spring force per pair, N (Friction only)
    VecView fpair;           //!< force on pair_i from pair_j, N; pair_j feels the opposite
    double dt = 0;
    bool cohesion_in_cap = true;
};

//! Pairs handled by one work item: blocks on host backends, so that the inner loop (marked free of
//! loop-carried dependences: each pair writes only its own force, history and bond flag) can
//! vectorise; one pair per work item on devices.
constexpr int pair_block = std::is_same_v<MemSpace, Kokkos::HostSpace> ? 256 : 1;

//! The pair kernel as a functor (not a lambda: nvcc refuses a variable first captured inside an
//! `if constexpr` branch of an extended lambda). Bonded / Friction / InCap select the instantiation
//! on the host: a scene without bonds or friction never runs (or allocates) that code.
template <bool Bonded, bool Friction, bool InCap> struct PairForceKernel {
    PairForceData d;
    int npairs = 0;

    KOKKOS_INLINE_FUNCTION void operator()(int block) const
    {
        // local handles, so that the compiler sees no store through them can change them
        const auto x = d.x;
        const auto v = d.v;
        const auto rad = d.radius;
        const auto mat = d.material;
        const auto pi = d.pair_i;
        const auto pj = d.pair_j;
        const auto rules = d.rules;
        const int nmat = d.nmat;
        const auto pair_bond = d.pair_bond;
        const auto broken = d.bond_broken;
        const auto hist = d.history;
        const auto fp = d.fpair;
        const double dt = d.dt;
        const int end = (block + 1) * pair_block < npairs ? (block + 1) * pair_block : npairs;
#pragma GCC ivdep
        for (int p = block * pair_block; p < end; ++p) {
            const int i = pi(p), j = pj(p);
            // geometry: n from i to j, t = (-n_y, n_x)
            const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
            const double r = dem_sqrt(dx * dx + dy * dy);
            const double inv_r = 1.0 / r;
            const double nx = dx * inv_r, ny = dy * inv_r;
            const double R = rad(i) + rad(j);
            const PairRule& rule = rules(mat(i) * nmat + mat(j));
            // bond state: an intact bond breaks irreversibly at r >= (1 + eps_b) R
            bool bonded = false;
            if constexpr (Bonded) {
                const int b = pair_bond(p);
                if (b >= 0 && !broken(b)) {
                    if (NormalSpring::breaks(r, R, rule.eps_b))
                        broken(b) = 1;
                    else
                        bonded = true;
                }
            }
            // eq. 1: normal force, compressive positive
            const double fn = NormalSpring::force(rule.kn, r, R, bonded);
            double fx = -fn * nx, fy = -fn * ny;
            // eq. 2: tangential spring with Coulomb cap; all forces vanish once contact is lost
            // (computed for every pair, then selected: no branch in the loop)
            if constexpr (Friction) {
                double h = hist(p);
                const double vt = -(v(j, 0) - v(i, 0)) * ny + (v(j, 1) - v(i, 1)) * nx;
                const double fs_touching = CoulombSpring::force(h, rule.ks, vt, dt, rule.mu, rule.c0, fn, InCap);
                const bool touching = bonded || r < R;
                const double fs = touching ? fs_touching : 0.0;
                hist(p) = touching ? h : 0.0;
                fx += -fs * ny;
                fy += fs * nx;
            }
            fp(p, 0) = fx;
            fp(p, 1) = fy;
        }
    }
};

//! Pair forces for npairs pairs (see PairForceKernel).
template <bool Bonded, bool Friction, bool InCap> void compute_pair_forces(const PairForceData& d, int npairs)
{
    const int nblocks = (npairs + pair_block - 1) / pair_block;
    Kokkos::parallel_for("dem::contact::pair_forces", RangePolicy(0, nblocks),
                         PairForceKernel<Bonded, Friction, InCap>{d, npairs});
}

template <bool Bonded, bool Friction> void compute_pair_forces(const PairForceData& d, int npairs)
{
    if (d.cohesion_in_cap)
        compute_pair_forces<Bonded, Friction, true>(d, npairs);
    else
        compute_pair_forces<Bonded, Friction, false>(d, npairs);
}

//! f(i) = sum of its pair forces (fixed CSR order) + walls + m g. Kinematic particles get their
//! force too (it is the reaction their body feels). Walls are tested only for particles flagged
//! near_wall(i) (within r + skin of a wall at the last rebuild; see Engine::rebuild).
//!
//! On the Serial backend (and unless `portable`) the same sums are formed by one serial scatter of
//! the pair forces in pair order, which adds each particle's terms in exactly its CSR row order (a
//! pair (i, j), i < j, lies in i's block of the half list, and the blocks are in ascending i), so
//! both paths give the same bits; the scatter avoids the gather's data-dependent row loop.
void gather_forces(const VecView& f, const VecView& x, const View1<double>& radius, const View1<double>& mass,
                   const NeighbourList& nl, const VecView& fpair, const View1<WallSegment>& walls, int nwalls,
                   const View1<int>& near_wall, double gx, double gy, bool portable = false);

//! near(i) = 1 when particle i is within r_i + reach of some wall, else 0.
void flag_near_walls(const State& s, const View1<WallSegment>& walls, int nwalls, double reach, const View1<int>& near);

}  // namespace stratadem
