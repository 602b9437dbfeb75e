#pragma once
//! \file walls.hpp  The four walls of a lab sample: where they are, the stress on each, and a
//! servo that drives them to a target stress. Stresses compressive positive, Pa.
#include "core/spec/lab_spec.hpp"
#include "experiments/rocklab/sample.hpp"

namespace stratadem {

class LabWalls {
public:
    LabWalls(LabSample& s, const LabSpec& lab);

    double y_bottom() const;
    double y_top() const;
    double x_left() const;
    double x_right() const;
    double height() const { return y_top() - y_bottom(); }
    double span() const { return x_right() - x_left(); }

    //! Compressive stress on wall w: the push of the particles on it over the face length, Pa
    //! (platens: over the lateral walls' span, or `face` when given).
    double stress(int w, double face = 0) const;
    //! Moves wall w outward (negative: inward) at speed v, m/s.
    void move_out(int w, double v);
    //! Sets wall w's speed to remove a fraction lab.servo_gain of its stress error per step (judged
    //! with the lattice modulus 2 kn / sqrt(3), the stiffest the packing can be), capped at ten times
    //! the platens' strain rate. Returns the stress it measured.
    double servo(int w, double target);
    void stop_all();

private:
    LabSample& s_;
    const LabSpec& lab_;
    Engine& e_;
    double e_lattice_ = 0;
};

//! Servo-controls all four walls to `target` (Pa) until every wall stress stays within `tolerance`
//! (Pa) for 500 steps; returns the steps taken. Throws std::runtime_error after 2e6 steps.
long consolidate(LabSample& s, const LabSpec& lab, double target, double tolerance);

}  // namespace stratadem
