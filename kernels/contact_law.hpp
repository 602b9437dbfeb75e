#pragma once
//! \file contact_law.hpp  The pair interaction laws of the seed paper (eqs. 1 and 2) as small,
//! trivially copyable structs whose members are pure functions, callable inside kernels.
//!
//! Conventions: n is the unit vector from particle i to particle j, t = (-n_y, n_x) the unit tangent.
//! Normal forces are returned compressive-positive (fn > 0 pushes i away from j; fn < 0 is bond
//! tension). Tangential forces are the component along t of the force on i. Units: N, m, s.
#include "kernels/types.hpp"

namespace stratadem {

//! How a pair of materials interacts (one entry of the pair-rule table). SI units.
struct PairRule {
    double kn = 0;     //!< normal spring stiffness, N/m
    double ks = 0;     //!< tangential spring stiffness, N/m
    double mu = 0;     //!< Coulomb friction coefficient
    double c0 = 0;     //!< cohesion, N
    double eps_b = 0;  //!< bond breaking strain: r0 = (1 + eps_b) * R
    int bond = 0;      //!< 0: never bonded, 1: bonded, 2: bonded only within one layer

    KOKKOS_INLINE_FUNCTION bool frictional() const { return ks > 0 || mu > 0 || c0 > 0; }
};

//! Eq. 1, the repulsive-attractive normal spring. R = r_i + r_j is the equilibrium distance.
struct NormalSpring {
    //! Compressive-positive normal force: kn (R - r) for an intact bond (tension allowed) or an
    //! overlapping unbonded pair; zero for an unbonded pair that does not overlap.
    KOKKOS_INLINE_FUNCTION static double force(double kn, double r, double R, bool bonded)
    {
        const double fn = kn * (R - r);
        return (bonded || r < R) ? fn : 0.0;
    }
    //! True when an intact bond must break irreversibly: r >= r0 = (1 + eps_b) R.
    KOKKOS_INLINE_FUNCTION static bool breaks(double r, double R, double eps_b) { return r >= (1.0 + eps_b) * R; }
};

//! Eq. 2, the tangential spring with history and a Coulomb limit with cohesion.
//! `history` is the stored spring force along t (N); it is updated incrementally from the relative
//! tangential velocity vt = (v_j - v_i) . t, so it stays on the current tangent as the pair rotates.
struct CoulombSpring {
    //! cohesion_in_cap = true:  dFs = ks vt dt, |Fs| <= c0 + mu max(fn, 0)           (SCIENCE.md §2)
    //! cohesion_in_cap = false: Fs = ks Xs + c0 sign(Xs), |Fs| <= mu max(fn, 0)      (eq. 2 as printed);
    //!                          on sliding the spring part is reset to mu max(fn,0) - c0 (>= 0).
    //! Returns the tangential force on i along t and updates history.
    KOKKOS_INLINE_FUNCTION static double force(double& history, double ks, double vt, double dt, double mu, double c0,
                                               double fn, bool cohesion_in_cap)
    {
        const double fn_c = fn > 0.0 ? fn : 0.0;
        double spring = history + ks * vt * dt;
        if (cohesion_in_cap) {
            const double cap = c0 + mu * fn_c;
            spring = spring > cap ? cap : (spring < -cap ? -cap : spring);
            history = spring;
            return spring;
        }
        const double sign = spring > 0.0 ? 1.0 : (spring < 0.0 ? -1.0 : 0.0);
        const double cap = mu * fn_c;
        double fs = spring + sign * c0;
        if (fs * sign > cap) {
            fs = sign * cap;
            const double rest = cap - c0;
            spring = sign * (rest > 0.0 ? rest : 0.0);
        }
        history = spring;
        return fs;
    }
};

//! A straight wall segment from a to b: frictionless, two-sided, linear repulsion of stiffness kn.
struct WallSegment {
    double ax = 0, ay = 0, bx = 0, by = 0;  //!< end points, m
    double kn = 0;                          //!< N/m
    int body = -1;                          //!< driving body, -1 fixed

    //! Force on a disc of radius r at (px, py) from this wall, added to (fx, fy).
    KOKKOS_INLINE_FUNCTION void add_force(double px, double py, double r, double& fx, double& fy) const
    {
        const double ex = bx - ax, ey = by - ay;
        const double qx = px - ax, qy = py - ay;
        const double len2 = ex * ex + ey * ey;
        // most discs are farther than r from the wall's line: reject them without a division
        const double cross = qx * ey - qy * ex;
        if (cross * cross >= r * r * len2) return;
        double s = (qx * ex + qy * ey) / len2;
        s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
        const double dx = qx - s * ex, dy = qy - s * ey;
        const double d2 = dx * dx + dy * dy;
        if (d2 < r * r && d2 > 0.0) {
            const double d = dem_sqrt(d2);
            const double push = kn * (r - d) / d;  // along (dx, dy)/d, away from the wall
            fx += push * dx;
            fy += push * dy;
        }
    }
};

}  // namespace stratadem
