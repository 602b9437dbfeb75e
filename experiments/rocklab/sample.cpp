#include "experiments/rocklab/sample.hpp"

#include "core/geometry/deposition.hpp"
#include "core/geometry/packing.hpp"
#include "experiments/rocklab/walls.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/energy.hpp"
#include "kernels/particles.hpp"

#include <algorithm>
#include <cmath>

namespace stratadem {

LabGeometry lab_geometry(const SceneSpec& spec)
{
    const LabSpec& l = spec.lab;
    LabGeometry g;
    g.rmin = l.radius_min * l.scale();
    g.rmax = l.radius_max * l.scale();
    g.mean_radius = RadiusDraw(g.rmin, g.rmax, l.radius_classes).mean();
    g.width = l.width_diameters * 2 * g.mean_radius;
    g.height = l.aspect * g.width;
    g.bond_tolerance = l.bond_tolerance * l.scale();
    return g;
}

std::vector<PairRule> lab_pair_rules(const SceneSpec& spec)
{
    std::vector<PairRule> rules = pair_rule_table(spec);
    for (PairRule& r : rules) r.c0 *= cohesion_scale(spec.lab.resolution);  // core/spec/resolution.hpp
    return rules;
}

std::vector<Disc> floor_row(double length, double r)
{
    std::vector<Disc> floor;
    for (double x = r; x < length; x += 2 * r) floor.push_back({x, -r, r});
    return floor;
}

namespace {

//! Lets the sample come to rest with the walls stopped (damped), for at most lab.relax_time.
void relax(LabSample& sample, const LabSpec& lab)
{
    Engine& e = *sample.scene.engine;
    const MaterialSpec& m = sample.scene.spec.materials[sample.material];
    const long chunk = 500;
    const long steps = static_cast<long>(std::ceil(lab.relax_time / sample.scene.dt));
    for (long done = 0; done < steps; done += chunk) {
        e.run(chunk);
        const double u = pair_elastic_energy(e.state(), e.neighbours(), e.pair_forces(), m.kn, m.ks);
        if (kinetic_energy(e.state()) <= 1e-6 * u) break;
    }
}

//! Moves the walls in `steps` steps so that each touches the sample's face (lateral walls: or stands
//! `off` metres away from it), then stops them.
void place_walls(LabSample& sample, bool lateral_walls, long steps)
{
    Engine& e = *sample.scene.engine;
    const HostState h = to_host(e.state());
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int i = 0; i < h.n; ++i) {
        x0 = std::min(x0, h.x(i, 0) - h.radius(i));
        x1 = std::max(x1, h.x(i, 0) + h.radius(i));
        y0 = std::min(y0, h.x(i, 1) - h.radius(i));
        y1 = std::max(y1, h.x(i, 1) + h.radius(i));
    }
    const double off = lateral_walls ? 0.0 : 10 * (x1 - x0);
    const double v = 1.0 / (steps * sample.scene.dt);
    const auto& b = e.bodies();
    e.set_body_velocity(bottom_platen, 0, (y0 - sample.y0 - b[bottom_platen].dy) * v);
    e.set_body_velocity(top_platen, 0, (y1 - sample.y1 - b[top_platen].dy) * v);
    e.set_body_velocity(left_wall, (x0 - off - sample.x0 - b[left_wall].dx) * v, 0);
    e.set_body_velocity(right_wall, (x1 + off - sample.x1 - b[right_wall].dx) * v, 0);
    e.set_bodies_moving(true);
    e.run(steps);
    for (int w = 0; w < 4; ++w) e.set_body_velocity(w, 0, 0);
}

}  // namespace

LabSample make_lab_sample(const SceneSpec& spec, bool lateral_walls)
{
    const LabGeometry g = lab_geometry(spec);
    LabSample out;
    out.material = material_index(spec, spec.lab.material, "lab.material");

    // deposit into a box two r_max larger all round, on a floor of small discs, and keep the discs
    // whose centres fall in the sample: its faces are then cut through the packing, as a core is
    const double margin = 2 * g.rmax;
    const std::vector<Disc> floor = floor_row(g.width + 2 * margin, g.rmin);
    DepositionLimits lim;
    lim.x_left = 0;
    lim.x_right = g.width + 2 * margin;
    lim.sea_level = g.height + 2 * margin;
    Random rng(spec.seed);
    const RadiusDraw draw(g.rmin, g.rmax, spec.lab.radius_classes);
    std::vector<Disc> pack;
    if (spec.lab.packing == LabPacking::hex) {
        // rows of touching discs along the loading axis (x and y of hex_block swapped), so that the
        // free sides are straight rows, as in tests/physics/test_hex_elasticity.cpp
        pack = hex_block(static_cast<int>(g.width / (std::sqrt(3.0) * g.rmax)) + 1,
                         static_cast<int>(g.height / (2 * g.rmax)) + 1, g.rmax, margin + g.rmax, margin + g.rmax);
        for (Disc& d : pack) std::swap(d.x, d.y);
    } else {
        pack = deposit(floor, lim, draw.sizes(), [&] { return draw.next(rng); });
    }
    std::vector<Disc> sample;
    for (const Disc& d : pack)
        if (d.x >= margin && d.x <= margin + g.width && d.y >= margin && d.y <= margin + g.height)
            sample.push_back({d.x - margin, d.y - margin, d.r});
    out.x0 = out.y0 = 1e300;
    out.x1 = out.y1 = -1e300;
    for (const Disc& d : sample) {
        out.x0 = std::min(out.x0, d.x - d.r);
        out.x1 = std::max(out.x1, d.x + d.r);
        out.y0 = std::min(out.y0, d.y - d.r);
        out.y1 = std::max(out.y1, d.y + d.r);
    }

    out.width_for_stress = out.x1 - out.x0;
    // a hex block's rows (sqrt(3) r apart) each carry a strip sqrt(3) r wide
    if (spec.lab.packing == LabPacking::hex) {
        double xmin = 1e300, xmax = -1e300;
        for (const Disc& d : sample) xmin = std::min(xmin, d.x), xmax = std::max(xmax, d.x);
        out.width_for_stress = (std::round((xmax - xmin) / (std::sqrt(3.0) * g.rmax)) + 1) * std::sqrt(3.0) * g.rmax;
    }
    std::vector<double> density;
    for (const auto& m : spec.materials) density.push_back(m.density);
    const HostState h = make_particles(sample, density, std::vector<int>(sample.size(), out.material));

    const std::vector<PairRule> rules = lab_pair_rules(spec);

    // walls longer than the sample will ever grow, touching its faces
    const double kn = spec.materials[out.material].kn;
    const double reach = 12 * (out.width() + out.height());
    std::vector<WallSegment> walls{{out.x0 - reach, out.y0, out.x1 + reach, out.y0, kn, bottom_platen},
                                   {out.x0 - reach, out.y1, out.x1 + reach, out.y1, kn, top_platen},
                                   {out.x0, out.y0 - reach, out.x0, out.y1 + reach, kn, left_wall},
                                   {out.x1, out.y0 - reach, out.x1, out.y1 + reach, kn, right_wall}};
    std::vector<Body> bodies(4);

    EngineParams p = engine_params(spec);
    p.gx = p.gy = 0.0;  // the tests of SCIENCE.md §6 run without gravity
    out.scene.spec = spec;
    for (const auto& m : spec.materials) out.scene.material_names.push_back(m.name);
    out.scene.engine = std::make_unique<Engine>(p, h, rules, static_cast<int>(spec.materials.size()), walls, bodies);
    // the experiments bond their cover after it has settled under its own weight: the sample is
    // bonded likewise under an isotropic stress (lab.preload), then unloaded and left to come to rest
    const LabSpec& lab = spec.lab;
    choose_time_step(out.scene, "the lab sample");
    if (lab.preload > 0) consolidate(out, lab, lab.preload, 0.01 * lab.preload);
    out.bonds = out.scene.engine->create_bonds(g.bond_tolerance);
    choose_time_step(out.scene, "after bonding the lab sample");
    if (lab.preload > 0) consolidate(out, lab, 0.0, 0.01 * lab.preload);
    relax(out, lab);
    place_walls(out, lateral_walls, 200);
    return out;
}

}  // namespace stratadem
