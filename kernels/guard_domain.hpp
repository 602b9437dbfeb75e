#pragma once
//! \file guard_domain.hpp  The domain check of the stability guard: every free particle must stay in
//! a box. A particle that escapes (through a missing wall, an explosion, an instability) is named
//! with its id and position instead of growing the neighbour grid without bound.
#include "kernels/state.hpp"

#include <string>

namespace stratadem {

//! Box [x0, x1] x [y0, y1] (m) that the centres of the free particles must stay in. A box with
//! x1 <= x0 or y1 <= y0 (the default) switches the check off.
struct DomainBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  //!< m
    bool enabled() const { return x1 > x0 && y1 > y0; }
};

//! Lowest slot of a free (not kinematic) particle whose centre is outside the box, or -1 (also -1
//! when the box is disabled). A non-finite centre counts as outside.
int first_outside(const State& s, const DomainBox& box);

//! "" when every free particle is inside; otherwise the cause in words, naming the particle's id,
//! its position and velocity, and the box, e.g. "particle id 7 at (12, -130.4) m, velocity (0, -50)
//! m/s, left the domain guard.domain = [0, -100, 200, 300] m".
std::string domain_violation(const State& s, const DomainBox& box);

}  // namespace stratadem
