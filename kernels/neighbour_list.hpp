#pragma once
//! \file neighbour_list.hpp  Cell binning and a Verlet neighbour list with a skin.
//!
//! The list is a full CSR (every particle sees all its neighbours, rows sorted by partner slot)
//! plus a half list of pairs (i < j) that the pair kernel walks. `slot_pair` maps each CSR entry to
//! its pair with a sign, so the per-particle gather sums pair forces in a fixed order without
//! atomics: the result is bit-identical whatever the thread count.
#include "kernels/state.hpp"

namespace stratadem {

struct NeighbourList {
    int n = 0;                  //!< particles when built
    int nnz = 0;                //!< entries of the full list (2 * npairs)
    int npairs = 0;             //!< pairs (i < j)
    double skin = 0;            //!< m
    double cutoff_scale = 1.0;  //!< pair cutoff = cutoff_scale * (r_i + r_j) + skin
    double cell = 0;            //!< cell size used by the last build, m
    View1<int> row_offset;      //!< n+1
    View1<int> upper_start;     //!< n: first entry of row i with partner > i
    View1<int> neighbour;       //!< nnz partner slots, ascending within a row
    View1<int> slot_pair;       //!< nnz: p when the pair is stored as (i, j), ~p (= -p-1) when as (j, i)
    View1<int> pair_i, pair_j;  //!< npairs, pair_i < pair_j
    VecView x_at_build;         //!< positions at the last build, m
};

//! The arrays a list is built into.
struct NeighbourArrays {
    View1<int> row_offset, upper_start, neighbour, slot_pair, pair_i, pair_j;
    VecView x_at_build;
};

//! Work arrays kept from one build to the next and grown when too small. The list is built into
//! lists[next], which then flips: a list stays valid until the second build after it.
struct NeighbourWorkspace {
    View1<std::int64_t> key;
    View1<int> order, cell_of, cell_start, count, pair_offset, match;
    View1<int> perm;  //!< reorder_by_cell's permutation
    NeighbourArrays lists[2];
    int next = 0;
};

//! Pair index of a slot_pair entry (branch-free: s >= 0 gives s, s < 0 gives ~s).
KOKKOS_INLINE_FUNCTION int slot_pair_index(int s)
{
    return s ^ (s >> 31);
}
//! +1 when the slot's particle is the pair's first (pair_i), -1 when it is the second.
KOKKOS_INLINE_FUNCTION double slot_pair_sign(int s)
{
    return static_cast<double>((s >> 31) | 1);
}

//! Build the list from the current positions (cutoff as above). Deterministic.
void build_neighbour_list(const State& s, double skin, double cutoff_scale, NeighbourList& nl, NeighbourWorkspace& ws);
//! The same with fresh arrays.
void build_neighbour_list(const State& s, double skin, double cutoff_scale, NeighbourList& nl);

//! Cell size for this state: 2 r_max cutoff_scale + skin.
double cell_size(const State& s, double skin, double cutoff_scale);

//! Reorder particles by cell (row-major cells, ties by current slot) for memory locality.
//! Returns perm with perm(new slot) = old slot (in ws.perm); every State array is permuted.
View1<int> reorder_by_cell(State& s, double cell, NeighbourWorkspace& ws);
View1<int> reorder_by_cell(State& s, double cell);

//! Old pair index of every new pair, or -1 if the pair is new. `perm` maps new slot -> old slot
//! (empty = identity; entries >= old.n are new particles).
//! The result lies in ws.match (valid until the next call).
View1<int> match_old_pairs(const NeighbourList& old_nl, const NeighbourList& new_nl, const View1<int>& perm,
                           NeighbourWorkspace& ws);
View1<int> match_old_pairs(const NeighbourList& old_nl, const NeighbourList& new_nl, const View1<int>& perm);

//! values(p) = old_values(match(p)) for an old pair, 0 for a new one (match from match_old_pairs).
void remap_pair_values(const View1<int>& match, const View1<double>& old_values, const View1<double>& values);

}  // namespace stratadem
