#pragma once
//! \file time_step.hpp  Critical time step of the explicit (velocity-Verlet) scheme: dt_crit = 2 / sqrt(lambda_max),
//! lambda_max the largest eigenvalue of M^-1 K (K the linearised stiffness of pairs, bonds and walls).
//!
//! Two estimates (scene key `time.estimate`, docs/scenes.md; derivations in docs/stability.md):
//! - **global** (the original one): Gershgorin with the worst particle everywhere, lambda_max <=
//!   2 Z k_max / m_min, with Z the largest coordination (contacts + bonds, floored at
//!   time.min_coordination), k_max the stiffest kn + ks of any rule or wall, m_min the lightest free
//!   particle. Exact for two equal free discs on one spring (Z = 1) and for the shortest mode of a long
//!   chain (Z = 2); conservative for lattices (hex: true dt_crit 0.816 sqrt(m/kn), bound 0.577 sqrt(m/kn)).
//! - **local**: Gershgorin row by row of the symmetric M^-1/2 K M^-1/2, with the stiffness each particle
//!   carries: lambda_max <= max_i [ sum_j k_ij / m_i + sum_(j free) k_ij / sqrt(m_i m_j) + sum_w k_w / m_i ],
//!   k_ij = max(kn, ks + kn |r - R| / r) the norm of the pair's 2 x 2 stiffness block (normal kn, tangential
//!   ks plus the geometric stiffness of the loaded spring, |r - R| / r capped at 1), k_w = kn for a wall (its
//!   geometric term, only at a segment's end point, is capped at 1 as well). Proof:
//!   x^T K x = sum_p (x_i - x_j)^T B_p (x_i - x_j) <= sum_p k_p |x_i - x_j|^2, and with y = M^1/2 x,
//!   |y_i / sqrt(m_i) - y_j / sqrt(m_j)|^2 <= (1 + sqrt(m_i/m_j)) |y_i|^2 / m_i + (1 + sqrt(m_j/m_i)) |y_j|^2 / m_j
//!   (2ab <= a^2 + b^2); a kinematic partner does not move (x_j = 0): only the diagonal term stays.
//!   The pairs counted are every intact bond and every listed pair closer than `reach` to touching (the
//!   engine uses its skin: particles and walls move less than half the skin between two rebuilds, so no
//!   other pair can touch before the next one), and every wall closer than r + reach. Exact for two equal
//!   discs on one spring and for an infinite chain; the hex lattice with ks = 0 gives 12 kn / m, as the global one.
//! Both ignore the drag (alpha dt << 1 in practice) and the normal-tangential coupling mu kn of a sliding
//! contact; time.safety covers them.
#include "kernels/contact_law.hpp"
#include "kernels/neighbour_list.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include "core/spec/step_estimate.hpp"

namespace stratadem {

struct CriticalStep {
    double dt = 0;  //!< s
    StepEstimate estimate = StepEstimate::global;
    double lambda = 0;  //!< 1/s^2: the bound on the largest eigenvalue of M^-1 K that gives dt
    // global estimate
    double k_max = 0;      //!< N/m
    double m_min = 0;      //!< kg
    int coordination = 0;  //!< Z used (max of measured and the floor)
    int measured = 0;      //!< largest measured coordination
    // local estimate
    std::int64_t id = -1;  //!< the particle whose row gives lambda (the smallest id among equal rows)
    int partners = 0;      //!< its stiff partners (pairs and walls)
};

//! The engine's re-estimate of the critical step at every neighbour-list rebuild and bond creation
//! (Engine::check_time_step). A step above the re-estimate stops the run with a GuardError.
struct StepCheck {
    bool on = false;
    StepEstimate estimate = StepEstimate::global;
    int min_coordination = 6;  //!< floor of Z for the global estimate
    long evaluations = 0;      //!< re-estimates done
    double smallest = 0;       //!< smallest critical step re-estimated, s (0: none yet)
};

//! What the estimate rests on, for messages: "k_max = .. N/m, m_min = .. kg, coordination Z" (global) or
//! "local estimate: particle id K with N stiff partners".
std::string describe(const CriticalStep& c);

//! Largest number of touching or bonded partners of any particle (walls counted as partners).
int max_coordination(const State& s, const NeighbourList& nl, const View1<int>& pair_bond,
                     const View1<int>& bond_broken, const View1<WallSegment>& walls, int nwalls);

//! The global estimate.
CriticalStep critical_step(const State& s, int coordination_measured, int min_coordination,
                           const std::vector<PairRule>& rules, const std::vector<WallSegment>& walls);

//! What the local estimate and the power iteration read: the pairs of the neighbour list (rules
//! nmat x nmat on the device), the bonds (pair_bond may be empty: no bonds) and the walls.
struct StiffnessInput {
    State s;
    NeighbourList nl;
    View1<int> pair_bond, bond_broken;
    View1<PairRule> rules;
    int nmat = 1;
    View1<WallSegment> walls;
    int nwalls = 0;
    double reach = 0;  //!< m: unbonded pairs and walls closer than this to touching count
};

//! The local estimate (a max reduction over particles: exact, independent of the order).
CriticalStep local_critical_step(const StiffnessInput& in);

//! Largest eigenvalue of M^-1 K, 1/s^2, by `iterations` power iterations on M^-1/2 K M^-1/2 from a fixed
//! start (a hash of the ids), K = sum over the pairs counted as above of kn n n^T + ks t t^T, walls
//! kn n n^T (no geometric stiffness). The Rayleigh quotient of the last iterate: a lower bound of the true
//! value that rises with the iterations. Deterministic (fixed-order sums).
double stiffness_eigenvalue(const StiffnessInput& in, int iterations);

}  // namespace stratadem
