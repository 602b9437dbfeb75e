#pragma once
// Small helpers shared by the physics tests: build an Engine from a few discs.
#include "kernels/engine.hpp"
#include "kernels/particles.hpp"

#include <vector>

namespace stratadem::testing {

//! A single-material pair-rule table.
inline std::vector<PairRule> one_rule(double kn, double ks = 0, double mu = 0, double c0 = 0, double eps_b = 0.01,
                                      int bond = 0)
{
    PairRule r;
    r.kn = kn;
    r.ks = ks;
    r.mu = mu;
    r.c0 = c0;
    r.eps_b = eps_b;
    r.bond = bond;
    return {r};
}

//! Parameters without gravity or damping.
inline EngineParams quiet_params(double dt)
{
    EngineParams p;
    p.gx = 0;
    p.gy = 0;
    p.damping = 0;
    p.dt = dt;
    p.guard_max_speed = 1e30;
    return p;
}

}  // namespace stratadem::testing
