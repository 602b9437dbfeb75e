#pragma once
//! \file bonds.hpp  Breakable elastic bonds, stored as their own list keyed by permanent particle ids
//! (so reordering particles never touches them). A bond, once broken, stays broken.
#include "kernels/contact_law.hpp"
#include "kernels/neighbour_list.hpp"

#include <utility>
#include <vector>

namespace stratadem {

struct Bonds {
    int count = 0;             //!< number of bonds (intact and broken)
    View1<std::int64_t> a, b;  //!< particle ids, a < b, sorted by (a, b)
    View1<int> broken;         //!< 0 intact, 1 broken (irreversible, one flag per bond: symmetric)
    View1<int> offset;         //!< bonds of id a are [offset(a), offset(a+1)); size max id + 2
};

//! Bond every listed pair with r - (r_i + r_j) < tolerance whose pair rule allows it (rule.bond 1,
//! or 2 and same layer), and whose two particles are not both kinematic. Existing bonds are kept
//! with their state; pairs whose ids are both below min_id are skipped (so growth strata bond
//! without healing old contacts). Returns the number of new bonds.
int create_bonds(const State& s, const NeighbourList& nl, const View1<PairRule>& rules, int nmat, double tolerance,
                 Bonds& bonds, std::int64_t min_id = 0);

//! Replace the bond list (host vectors of ids; a < b not required; duplicates removed).
void set_bonds(const std::vector<std::int64_t>& a, const std::vector<std::int64_t>& b, const std::vector<int>& broken,
               std::int64_t id_limit, Bonds& bonds);

//! Index of the intact bond of every listed pair, or -1 (none, or broken: the pair kernel reads no bond flag).
View1<int> bonds_of_pairs(const State& s, const NeighbourList& nl, const Bonds& bonds);

//! Mark broken every intact bond whose pair is no longer in the neighbour list (it is then
//! farther apart than the list cutoff, itself beyond r0).
void break_unlisted_bonds(const NeighbourList& nl, const View1<int>& pair_bond, Bonds& bonds);

int count_broken(const Bonds& bonds);

//! The intact bonds as (a, b) id pairs, in the list's order (host copies: for exporters and checks).
std::vector<std::pair<std::int64_t, std::int64_t>> intact_bond_ids(const Bonds& bonds);

}  // namespace stratadem
