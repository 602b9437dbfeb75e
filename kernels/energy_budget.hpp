#pragma once
//! \file energy_budget.hpp  Mechanical energy of a scene (J per metre of thickness), in fixed-order
//! sums: kinetic, the pair springs (normal and tangential, each pair with its own rule), the wall
//! springs, and gravity. With no damping, no friction sliding, no bond breaking and no moving body
//! the total is conserved by the dynamics; its drift measures the integrator.
#include "kernels/engine.hpp"

#include <vector>

namespace stratadem {

struct EnergyBudget {
    double kinetic = 0;       //!< sum m v^2 / 2 of the free particles, J
    double pair_elastic = 0;  //!< sum fn^2 / (2 kn) + ft^2 / (2 ks) of the listed pairs (last evaluation), J
    double wall_elastic = 0;  //!< sum |F_wall|^2 / (2 kn_wall) over particles and walls, J
    double gravity = 0;       //!< -sum m (g . x) of the free particles (zero at the origin), J
    double elastic() const { return pair_elastic + wall_elastic; }
    double total() const { return kinetic + pair_elastic + wall_elastic + gravity; }
};

//! The budget of the engine's current state; `rules` is the engine's nmat x nmat pair-rule table
//! (pair_rule_table() of the scene). Uses the pair forces of the last force evaluation, which
//! step() leaves at the current positions.
EnergyBudget energy_budget(const Engine& e, const std::vector<PairRule>& rules, int nmat);
//! The same with the engine's own pair rules.
inline EnergyBudget energy_budget(const Engine& e)
{
    return energy_budget(e, e.pair_rules(), e.material_count());
}

}  // namespace stratadem
