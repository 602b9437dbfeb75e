#include "experiments/rocklab/walls.hpp"

#include "kernels/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stratadem {

LabWalls::LabWalls(LabSample& s, const LabSpec& lab)
    : s_(s), lab_(lab), e_(*s.scene.engine), e_lattice_(2 * s.scene.spec.materials[s.material].kn / std::sqrt(3.0))
{
}

double LabWalls::y_bottom() const
{
    return s_.y0 + e_.bodies()[bottom_platen].dy;
}
double LabWalls::y_top() const
{
    return s_.y1 + e_.bodies()[top_platen].dy;
}
double LabWalls::x_left() const
{
    return s_.x0 + e_.bodies()[left_wall].dx;
}
double LabWalls::x_right() const
{
    return s_.x1 + e_.bodies()[right_wall].dx;
}

double LabWalls::stress(int w, double face) const
{
    const bool lateral = w == left_wall || w == right_wall;
    if (face <= 0) face = lateral ? height() : span();
    double fx = 0, fy = 0;
    wall_reaction(e_.state(), e_.wall_view(), w, fx, fy);
    const double push = w == bottom_platen ? -fy : w == top_platen ? fy : w == left_wall ? -fx : fx;
    return push / face;
}

void LabWalls::move_out(int w, double v)
{
    const double vx = w == left_wall ? -v : w == right_wall ? v : 0.0;
    const double vy = w == bottom_platen ? -v : w == top_platen ? v : 0.0;
    e_.set_body_velocity(w, vx, vy);
}

double LabWalls::servo(int w, double target)
{
    const bool lateral = w == left_wall || w == right_wall;
    const double extent = lateral ? span() : height();
    const double s = stress(w);
    const double dt = s_.scene.dt;
    const double v = lab_.servo_gain * (s - target) / e_lattice_ * 0.5 * extent / dt;
    const double cap = 10 * lab_.strain_per_step * 0.5 * extent / dt;
    move_out(w, std::clamp(v, -cap, cap));
    return s;
}

void LabWalls::stop_all()
{
    for (int w = 0; w < 4; ++w) e_.set_body_velocity(w, 0, 0);
}

long consolidate(LabSample& s, const LabSpec& lab, double target, double tolerance)
{
    LabWalls walls(s, lab);
    Engine& e = *s.scene.engine;
    e.set_bodies_moving(true);
    const long max_steps = 2000000, hold = 500;
    long stable = 0, steps = 0;
    for (; steps < max_steps && stable < hold; ++steps) {
        double worst = 0;
        for (int w : {bottom_platen, top_platen, left_wall, right_wall})
            worst = std::max(worst, std::abs(walls.servo(w, target) - target));
        stable = worst < tolerance ? stable + 1 : 0;
        e.run(1);
    }
    walls.stop_all();
    if (stable < hold)
        throw std::runtime_error("lab: the sample did not reach the wall stress " + std::to_string(target) +
                                 " Pa (within " + std::to_string(tolerance) + " Pa) in " + std::to_string(max_steps) +
                                 " steps");
    return steps;
}

}  // namespace stratadem
