#pragma once
//! \file time_step.hpp  Critical time step of the explicit (velocity-Verlet) scheme.
//!
//! Gershgorin bound on the stiffness matrix: omega_max^2 <= 2 Z k_max / m_min, with Z the
//! largest coordination (contacts + bonds), k_max the stiffest kn + ks of any rule or wall, m_min the
//! lightest free particle. dt_crit = 2 / omega_max. Exact for two equal free discs on one spring
//! (Z = 1) and for the shortest mode of a long chain (Z = 2); conservative for lattices (hex: true
//! dt_crit 0.816 sqrt(m/kn), bound 0.577 sqrt(m/kn)).
#include "kernels/contact_law.hpp"
#include "kernels/neighbour_list.hpp"

#include <vector>

namespace stratadem {

struct CriticalStep {
    double dt = 0;          //!< s
    double k_max = 0;       //!< N/m
    double m_min = 0;       //!< kg
    int coordination = 0;   //!< Z used (max of measured and the floor)
    int measured = 0;       //!< largest measured coordination
};

//! Largest number of touching or bonded partners of any particle (walls counted as partners).
int max_coordination(const State& s, const NeighbourList& nl, const View1<int>& pair_bond,
                     const View1<int>& bond_broken, const View1<WallSegment>& walls, int nwalls);

CriticalStep critical_step(const State& s, int coordination_measured, int min_coordination,
                           const std::vector<PairRule>& rules, const std::vector<WallSegment>& walls);

} // namespace stratadem
