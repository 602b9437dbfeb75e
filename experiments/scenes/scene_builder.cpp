#include "experiments/scenes/scene_builder.hpp"

#include "core/spec/config_error.hpp"
#include "core/geometry/packing.hpp"
#include "core/scene/particle_file.hpp"
#include "kernels/particles.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace stratadem {
namespace {

int body_index(const SceneSpec& spec, const std::string& name)
{
    if (name.empty()) return -1;
    for (std::size_t b = 0; b < spec.bodies.size(); ++b)
        if (spec.bodies[b].name == name) return static_cast<int>(b);
    throw ConfigError(spec.source_file, "body", "\"" + name + "\"", "the name of a [[body]]");
}

int bond_code(BondRule r)
{
    return r == BondRule::none ? 0 : (r == BondRule::all ? 1 : 2);
}

//! Discs, material and layer of every initial particle.
struct InitialParticles {
    std::vector<Disc> discs;
    std::vector<int> material, layer;
};

InitialParticles initial_particles(const SceneSpec& spec)
{
    InitialParticles p;
    const ParticlesSpec& ps = spec.particles;
    switch (ps.source) {
    case ParticleSource::pack: {
        Random rng(spec.seed);
        const PackSpec& k = ps.pack;
        p.discs = loose_pack(k.x0, k.y0, k.x1, k.y1, k.radius_min, k.radius_max, k.radius_classes, 0.8, rng);
        p.material.assign(p.discs.size(), material_index(spec, k.material));
        // layers by height (again after settling), so bonds made at the start respect them too
        for (const Disc& d : p.discs)
            p.layer.push_back(k.layer_thickness > 0 ? static_cast<int>(std::max(0.0, d.y - k.y0) / k.layer_thickness)
                                                    : 0);
        break;
    }
    case ParticleSource::hex: {
        const HexSpec& h = ps.hex;
        p.discs = hex_block(h.rows, h.cols, h.radius, h.origin.x, h.origin.y);
        p.material.assign(p.discs.size(), material_index(spec, h.material));
        break;
    }
    case ParticleSource::file: {
        std::vector<std::string> names;
        for (const auto& m : spec.materials) names.push_back(m.name);
        const int def = ps.file.material.empty() ? -1 : material_index(spec, ps.file.material);
        const ParticleTable t = read_particle_file(ps.file.path, names, def);
        for (std::size_t i = 0; i < t.size(); ++i) p.discs.push_back({t.x[i], t.y[i], t.r[i]});
        p.material = t.material;
        p.layer = t.layer;
        break;
    }
    }
    if (p.discs.empty())
        throw ConfigError(spec.source_file, "particles.source", "(no particles)", "at least one particle");
    if (p.layer.empty()) p.layer.assign(p.discs.size(), 0);
    return p;
}

}  // namespace

int material_index(const SceneSpec& spec, const std::string& name, const std::string& key)
{
    for (std::size_t m = 0; m < spec.materials.size(); ++m)
        if (spec.materials[m].name == name) return static_cast<int>(m);
    throw ConfigError(spec.source_file, key, "\"" + name + "\"", "the name of a [[material]]");
}

EngineParams engine_params(const SceneSpec& spec)
{
    EngineParams p;
    p.gx = spec.gravity.x;
    p.gy = spec.gravity.y;
    p.damping = spec.damping;
    p.cohesion_in_cap = spec.cohesion == CohesionMode::cap;
    p.skin = spec.neighbour.skin;
    p.reorder_every = spec.neighbour.reorder_every;
    p.guard_max_speed = spec.guard.max_speed;
    p.guard_every = spec.guard.check_every;
    p.guard_domain = {spec.guard.domain_x0, spec.guard.domain_y0, spec.guard.domain_x1, spec.guard.domain_y1};
    return p;
}

std::vector<PairRule> pair_rule_table(const SceneSpec& spec)
{
    const int nm = static_cast<int>(spec.materials.size());
    std::vector<PairRule> table(static_cast<std::size_t>(nm) * nm);
    for (int a = 0; a < nm; ++a)
        for (int b = 0; b < nm; ++b) {
            const MaterialSpec& ma = spec.materials[a];
            const MaterialSpec& mb = spec.materials[b];
            PairRule r;
            if (a == b) {
                r = {ma.kn, ma.ks, ma.mu, ma.c0, ma.eps_b, bond_code(ma.bond)};
            } else {  // default between different materials: unbonded, the weaker of the two
                r = {std::min(ma.kn, mb.kn), std::min(ma.ks, mb.ks),       std::min(ma.mu, mb.mu),
                     std::min(ma.c0, mb.c0), std::min(ma.eps_b, mb.eps_b), 0};
            }
            table[static_cast<std::size_t>(a) * nm + b] = r;
        }
    for (const PairRuleSpec& pr : spec.pair_rules) {
        const int a = material_index(spec, pr.a), b = material_index(spec, pr.b);
        PairRule r{pr.kn, pr.ks, pr.mu, pr.c0, pr.eps_b, pr.bond ? (pr.within_layer ? 2 : 1) : 0};
        table[static_cast<std::size_t>(a) * nm + b] = r;
        table[static_cast<std::size_t>(b) * nm + a] = r;
    }
    return table;
}

Scene build_scene(const SceneSpec& spec)
{
    Scene scene;
    scene.spec = spec;
    for (const auto& m : spec.materials) scene.material_names.push_back(m.name);

    const InitialParticles init = initial_particles(spec);
    std::vector<double> density;
    for (const auto& m : spec.materials) density.push_back(m.density);
    HostState h = make_particles(init.discs, density, init.material);
    for (int i = 0; i < h.n; ++i) h.layer(i) = init.layer[i];
    for (const KinematicSpec& k : spec.kinematic) {
        const int b = body_index(spec, k.body);
        for (int i = 0; i < h.n; ++i)
            if (h.x(i, 0) >= k.x0 && h.x(i, 0) <= k.x1 && h.x(i, 1) >= k.y0 && h.x(i, 1) <= k.y1) h.body(i) = b;
    }

    const std::vector<PairRule> rules = pair_rule_table(spec);
    double kn_max = 0;
    for (const auto& r : rules) kn_max = std::max(kn_max, r.kn);
    std::vector<WallSegment> walls;
    for (const WallSpec& w : spec.walls)
        walls.push_back({w.from.x, w.from.y, w.to.x, w.to.y, w.kn > 0 ? w.kn : kn_max, body_index(spec, w.body)});
    std::vector<Body> bodies;
    for (const BodySpec& b : spec.bodies) bodies.push_back({b.velocity.x, b.velocity.y, 0, 0});

    scene.engine =
        std::make_unique<Engine>(engine_params(spec), h, rules, static_cast<int>(spec.materials.size()), walls, bodies);
    if (spec.stages.bond_at == BondAt::start) scene.engine->create_bonds(spec.stages.bond_tolerance);
    choose_time_step(scene, "start");
    return scene;
}

void choose_time_step(Scene& scene, const std::string& when)
{
    const TimeSpec& t = scene.spec.time;
    const StepEstimate estimate = t.estimate;
    scene.critical = scene.engine->critical_step(t.min_coordination, estimate);
    if (!(scene.critical.dt > 0) || !std::isfinite(scene.critical.dt)) {  // e.g. radii so small that r^2 underflows
        std::ostringstream os;
        os << "a scene whose critical time step at " << when << " is finite and > 0, not " << scene.critical.dt
           << " s (m_min = " << scene.critical.m_min << " kg, k_max = " << scene.critical.k_max
           << " N/m): check the smallest radius and density";
        throw ConfigError(scene.spec.source_file, "time.dt", t.dt_auto ? "\"auto\"" : std::to_string(t.dt), os.str());
    }
    if (t.dt_auto) {
        scene.dt = t.safety * scene.critical.dt;
    } else {
        if (t.dt > scene.critical.dt) {
            std::ostringstream os;
            os << "at most the critical time step " << scene.critical.dt << " s at " << when << " ("
               << describe(scene.critical) << "); use dt = \"auto\" or a smaller step";
            std::ostringstream v;
            v << t.dt;
            throw ConfigError(scene.spec.source_file, "time.dt", v.str(), os.str());
        }
        scene.dt = t.dt;
    }
    scene.engine->set_time_step(scene.dt);
    // from here on the engine re-estimates at every rebuild, deposition and bonding (a step above stops the run)
    StepCheck check = scene.engine->time_step_check();
    check.on = true;
    check.estimate = estimate;
    check.min_coordination = t.min_coordination;
    scene.engine->check_time_step(check);
}

std::string both_estimates(const Scene& scene)
{
    const int z = scene.spec.time.min_coordination;
    std::ostringstream os;
    os << "local " << scene.engine->critical_step(z, StepEstimate::local).dt << " s, global "
       << scene.engine->critical_step(z, StepEstimate::global).dt << " s";
    return os.str();
}

void assign_layers_by_height(Engine& engine, double y0, double thickness)
{
    layers_by_height(engine.state(), y0, thickness);
}

int layer_and_bond(Scene& scene, const SettledBonding& step)
{
    if (step.layer_thickness > 0) assign_layers_by_height(*scene.engine, step.layer_y0, step.layer_thickness);
    if (step.adjust_layers) step.adjust_layers();
    if (!step.bond) return -1;
    const int bonds = scene.engine->create_bonds(step.tolerance);
    choose_time_step(scene, step.label);
    return bonds;
}

int finish_generic_settle(Scene& scene)
{
    const SceneSpec& spec = scene.spec;
    const PackSpec& pack = spec.particles.pack;
    SettledBonding step;
    if (spec.particles.source == ParticleSource::pack)
        step.layer_y0 = pack.y0, step.layer_thickness = pack.layer_thickness;
    step.bond = spec.stages.bond_at == BondAt::after_settle;
    step.tolerance = spec.stages.bond_tolerance;
    return layer_and_bond(scene, step);
}

Frame frame_of(const Scene& scene, const std::string& label)
{
    const Engine& e = *scene.engine;
    const HostState h = to_host(e.state());
    Frame f;
    f.step = e.step_count();
    f.time = e.time();
    f.label = label;
    f.material_names = scene.material_names;
    // snapshots list particles by id, whatever their current slots
    std::vector<int> order(h.n);
    for (int i = 0; i < h.n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return h.id(a) < h.id(b); });
    for (int i : order) {
        f.x.push_back(h.x(i, 0));
        f.y.push_back(h.x(i, 1));
        f.vx.push_back(h.v(i, 0));
        f.vy.push_back(h.v(i, 1));
        f.radius.push_back(h.radius(i));
        f.material.push_back(h.material(i));
        f.layer.push_back(h.layer(i));
        f.package.push_back(h.package(i));
        f.body.push_back(h.body(i));
        f.id.push_back(h.id(i));
    }
    const Bonds& b = e.bonds();
    if (b.count > 0) {
        auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.a);
        auto bb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.b);
        auto br = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.broken);
        for (int k = 0; k < b.count; ++k) {
            f.bond_a.push_back(a(k));
            f.bond_b.push_back(bb(k));
            f.bond_broken.push_back(static_cast<std::uint8_t>(br(k)));
        }
    }
    return f;
}

}  // namespace stratadem
