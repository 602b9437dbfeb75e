#pragma once
//! \file forces.hpp  Force kernels: a flat loop over pairs writing one force per pair (the pair owns
//! its bond entry and tangential history), then a per-particle gather in a fixed order plus walls
//! and gravity (on Serial, a serial scatter with the same bits). No atomics: every kernel writes only
//! what its own index owns.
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
    View1<int> block_rule;   //!< per block of pair_block pairs: the rule all its pairs share, or -1 (block_rules)
    View1<int> pair_bond;    //!< index of a pair's intact bond or -1; set to -1 when it breaks (Bonded only)
    View1<int> bond_broken;  //!< per bond, written when one breaks (Bonded only)
    View1<double> history;   //!< tangential spring force per pair, N (Friction only)
    VecView fpair;           //!< force on pair_i from pair_j, N; pair_j feels the opposite
    double dt = 0;
    bool cohesion_in_cap = true;
};

//! What the per-particle force sum reads and writes besides the pair forces, and its two rules
//! besides the pair terms (one owner for the gather and the scatter).
struct ForceSumData {
    VecView f, x;
    View1<double> radius, mass;
    View1<WallSegment> walls;
    int nwalls = 0;
    View1<int> near_wall;   //!< per particle: near a wall at the last rebuild (only those are tested)
    double gx = 0, gy = 0;  //!< gravity, m/s^2

    //! m g: the first term of every particle's sum.
    KOKKOS_INLINE_FUNCTION void gravity(int i, double& fx, double& fy) const
    {
        fx = mass(i) * gx;
        fy = mass(i) * gy;
    }
    //! The walls' forces on particle i, added to (fx, fy): the last terms (only a few particles are near one).
    KOKKOS_INLINE_FUNCTION void add_walls(int i, double& fx, double& fy) const
    {
        if (near_wall(i))
            for (int w = 0; w < nwalls; ++w) walls(w).add_force(x(i, 0), x(i, 1), radius(i), fx, fy);
    }
};

//! Pairs handled by one work item: blocks on host backends, so that the inner loop (marked free of
//! loop-carried dependences: each pair writes only its own force, history, pair_bond entry and bond
//! flag) can vectorise; one pair per work item on devices.
constexpr int pair_block = std::is_same_v<MemSpace, Kokkos::HostSpace> ? 256 : 1;

//! Blocks of pair_block pairs covering npairs; block b is pairs [b * pair_block, pair_block_end(b, npairs)).
inline int pair_blocks(int npairs)
{
    return (npairs + pair_block - 1) / pair_block;
}
KOKKOS_INLINE_FUNCTION int pair_block_end(int block, int npairs)
{
    const int end = (block + 1) * pair_block;
    return end < npairs ? end : npairs;
}

//! The entry of the nmat x nmat rule table for the pair (i, j): one owner of the lookup.
KOKKOS_INLINE_FUNCTION int pair_rule_index(const View1<int>& material, int nmat, int i, int j)
{
    return material(i) * nmat + material(j);
}

//! block_rule(b) = the index into the rule table (material(i) * nmat + material(j)) shared by every pair of
//! block b (pairs [b * pair_block, (b + 1) * pair_block)), or -1 when the block mixes rules or `per_pair`.
//! A shared rule is read once per block instead of gathered per pair (the same values, so the same bits).
//! Valid until the next rebuild: materials change only with the particles, and that rebuilds the list.
void block_rules(const State& s, const NeighbourList& nl, int nmat, bool per_pair, const View1<int>& block_rule);

//! The force of one pair, as a functor (not a lambda: nvcc refuses a variable first captured inside an
//! `if constexpr` branch of an extended lambda). Bonded / Friction / InCap select the instantiation
//! on the host: a scene without bonds or friction never runs (or allocates) that code.
template <bool Bonded, bool Friction, bool InCap> struct PairForceKernel {
    PairForceData d;
    int npairs = 0;

    //! The pair's rule: the block's shared one, or looked up from the two materials.
    template <bool Shared>
    KOKKOS_INLINE_FUNCTION static const PairRule& rule_of(const PairForceData& l, const PairRule& shared, int i, int j)
    {
        if constexpr (Shared)
            return shared;
        else
            return l.rules(pair_rule_index(l.material, l.nmat, i, j));
    }

    //! Force on pair_i(p) from pair_j(p) into (fx, fy); updates the pair's history and bond entry.
    //! l is the caller's local copy of d, so that the compiler sees no store here can change a handle.
    //! Shared: every pair of this block has the rule `shared` (block_rules), else each looks its own up.
    //! A bond that breaks is entered as -2 - b in pair_bond and any_broke set: record_breaks finishes it.
    template <bool Shared>
    KOKKOS_INLINE_FUNCTION static void pair_force(const PairForceData& l, const PairRule& shared, int p, double& fx_out,
                                                  double& fy_out, int& any_broke)
    {
        const int i = l.pair_i(p), j = l.pair_j(p);
        // geometry: n from i to j, t = (-n_y, n_x)
        const double dx = l.x(j, 0) - l.x(i, 0), dy = l.x(j, 1) - l.x(i, 1);
        const double r = dem_sqrt(dx * dx + dy * dy);
        const double inv_r = 1.0 / r;
        const double nx = dx * inv_r, ny = dy * inv_r;
        const double R = l.radius(i) + l.radius(j);
        const PairRule& rule = rule_of<Shared>(l, shared, i, j);
        // bond state: an intact bond breaks irreversibly at r >= (1 + eps_b) R. pair_bond lists
        // intact bonds only, so the vector loop reads and writes pair_bond contiguously and touches
        // no bond flag (a gather and a scatter per pair otherwise)
        bool bonded = false;
        if constexpr (Bonded) {
            const int b = l.pair_bond(p);
            if (b >= 0) {
                if (NormalSpring::breaks(r, R, rule.eps_b)) {
                    l.pair_bond(p) = -2 - b;
                    any_broke = 1;
                } else {
                    bonded = true;
                }
            }
        }
        // eq. 1: normal force, compressive positive
        const double fn = NormalSpring::force(rule.kn, r, R, bonded);
        double fx = -fn * nx, fy = -fn * ny;
        // eq. 2: tangential spring with Coulomb cap; all forces vanish once contact is lost
        // (computed for every pair, then selected: no branch in the loop)
        if constexpr (Friction) {
            double h = l.history(p);
            const double vt = -(l.v(j, 0) - l.v(i, 0)) * ny + (l.v(j, 1) - l.v(i, 1)) * nx;
            const double fs_touching = CoulombSpring::force(h, rule.ks, vt, l.dt, rule.mu, rule.c0, fn, InCap);
            const bool touching = bonded || r < R;
            const double fs = touching ? fs_touching : 0.0;
            l.history(p) = touching ? h : 0.0;
            fx += -fs * ny;
            fy += fs * nx;
        }
        fx_out = fx;
        fy_out = fy;
    }

    //! The bonds that broke among pairs [begin, end) (rare): flag them, drop them from pair_bond.
    //! Each bond has one pair, so no two work items write the same flag.
    KOKKOS_INLINE_FUNCTION static void record_breaks(const PairForceData& l, int begin, int end)
    {
        for (int p = begin; p < end; ++p)
            if (l.pair_bond(p) <= -2) {
                l.bond_broken(-2 - l.pair_bond(p)) = 1;
                l.pair_bond(p) = -1;
            }
    }

    KOKKOS_INLINE_FUNCTION void operator()(int block) const
    {
        const PairForceData l = d;
        const int begin = block * pair_block;
        const int end = pair_block_end(block, npairs);
        int any_broke = 0;
        const int k = l.block_rule(block);
        // read once: the loop broadcasts it instead of gathering (unused in a mixed block)
        const PairRule shared = k >= 0 ? l.rules(k) : PairRule{};
        if (k >= 0) {
#pragma GCC ivdep
            for (int p = begin; p < end; ++p) pair_force<true>(l, shared, p, l.fpair(p, 0), l.fpair(p, 1), any_broke);
        } else {
#pragma GCC ivdep
            for (int p = begin; p < end; ++p) pair_force<false>(l, shared, p, l.fpair(p, 0), l.fpair(p, 1), any_broke);
        }
        if constexpr (Bonded)
            if (any_broke) record_breaks(l, begin, end);
    }
};

//! f(i) = sum of its pair forces (fixed CSR order) + walls + m g: the portable per-particle gather.
void gather_forces(const ForceSumData& s, const NeighbourList& nl, const VecView& fpair);

//! On the Serial backend (and unless `portable`) the same sums are formed by one serial scatter of
//! the pair forces in pair order: m g, every pair force (+ on pair_i, - on pair_j), then the walls. A pair
//! (i, j), i < j, lies in i's block of the half list and the blocks are in ascending i, so each particle
//! gets its terms in exactly its CSR row order: the bits of the gather, without its data-dependent row loop.
#ifdef KOKKOS_ENABLE_SERIAL
void scatter_forces_serial(const ForceSumData& s, const NeighbourList& nl, const VecView& fpair);
#endif

//! Pair forces (into d.fpair, with history and bond state), then the force on every particle (into s.f).
//! Kinematic particles get their force too (it is the reaction their body feels). Walls are tested only
//! for particles flagged near_wall(i) (within r + skin of a wall at the last rebuild; see Engine::rebuild).
template <bool Bonded, bool Friction, bool InCap>
void compute_forces(const PairForceData& d, const ForceSumData& s, const NeighbourList& nl, bool portable)
{
    Kokkos::parallel_for("dem::contact::pair_forces", RangePolicy(0, pair_blocks(nl.npairs)),
                         PairForceKernel<Bonded, Friction, InCap>{d, nl.npairs});
#ifdef KOKKOS_ENABLE_SERIAL
    if constexpr (std::is_same_v<ExecSpace, Kokkos::Serial>) {
        if (!portable) {
            scatter_forces_serial(s, nl, d.fpair);
            return;
        }
    }
#endif
    gather_forces(s, nl, d.fpair);
}

template <bool Bonded, bool Friction>
void compute_forces(const PairForceData& d, const ForceSumData& s, const NeighbourList& nl, bool portable)
{
    if (d.cohesion_in_cap)
        compute_forces<Bonded, Friction, true>(d, s, nl, portable);
    else
        compute_forces<Bonded, Friction, false>(d, s, nl, portable);
}

//! near(i) = 1 when particle i is within r_i + reach of some wall, else 0.
void flag_near_walls(const State& s, const View1<WallSegment>& walls, int nwalls, double reach, const View1<int>& near);

}  // namespace stratadem
