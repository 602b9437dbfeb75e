#pragma once
//! \file integrator.hpp  Velocity-Verlet with viscous drag on the absolute velocity (eq. 4),
//! the drag taken implicitly in the second half-kick (SCIENCE.md §2):
//!   v_half = v + dt/2 (F/m - alpha v);  x += v_half dt;  F = F(x);  v = (v_half + dt/2 F/m) / (1 + alpha dt/2)
//! with drag force -alpha m v (alpha in 1/s). Kinematic particles move at their body's velocity.
#include "kernels/state.hpp"

namespace stratadem {

//! First half-kick and drift. body_velocity(b, :) is the current velocity of body b, m/s.
//! Returns the largest squared displacement from x_ref (the positions of the last neighbour-list
//! build), m^2, so the rebuild check costs no extra pass over the particles.
double kick_drift(const State& s, const VecView& body_velocity, double dt, double alpha, const VecView& x_ref);

//! Second half-kick with implicit drag (free particles only).
void kick(const State& s, double dt, double alpha);

}  // namespace stratadem
