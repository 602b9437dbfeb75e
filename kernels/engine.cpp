#include "kernels/engine.hpp"

#include "kernels/diagnostics.hpp"
#include "kernels/forces.hpp"
#include "kernels/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace stratadem {

Engine::Engine(const EngineParams& params, const HostState& particles, const std::vector<PairRule>& rules, int nmat,
               const std::vector<WallSegment>& walls, const std::vector<Body>& bodies)
    : params_(params), rules_host_(rules), nmat_(nmat), walls_host_(walls), bodies_(bodies)
{
    if (static_cast<int>(rules.size()) != nmat * nmat)
        throw std::invalid_argument("pair-rule table is not nmat x nmat");
    rules_ = View1<PairRule>("dem::rules", rules.size());
    auto hr = Kokkos::create_mirror_view(rules_);
    double eps_max = 0;
    for (std::size_t k = 0; k < rules.size(); ++k) {
        hr(k) = rules[k];
        friction_ = friction_ || rules[k].frictional();
        if (rules[k].bond != 0) eps_max = std::max(eps_max, rules[k].eps_b);
    }
    Kokkos::deep_copy(rules_, hr);
    cutoff_scale_ = 1.0 + eps_max;  // the list must hold every intact bond (r < r0)
    walls_ = View1<WallSegment>("dem::walls", walls.size());
    walls_mirror_ = Kokkos::create_mirror_view(walls_);
    copy_walls_to_device();
    body_velocity_ = VecView("dem::body_velocity", std::max<std::size_t>(bodies.size(), 1));
    body_velocity_host_ = Kokkos::create_mirror_view(body_velocity_);
    set_particles(particles);
}

void Engine::set_particles(const HostState& particles)
{
    from_host(particles, state_);
    if (params_.skin <= 0) {
        double rmin = 1e300;
        for (int i = 0; i < particles.n; ++i) rmin = std::min(rmin, particles.radius(i));
        params_.skin = 0.2 * rmin;
    }
    nl_ = NeighbourList{};  // history cannot be matched across an external change of particle slots
    history_ = View1<double>();
    rebuild();
    refresh_forces();
}

void Engine::append_particles(const HostState& extra)
{
    const int n0 = state_.n;
    State add;
    from_host(extra, add);
    state_.resize(n0 + extra.n);
    for_each_array_pair(state_, add, [&](auto& all, auto& part) {
        using V = std::decay_t<decltype(all)>;
        if constexpr (V::rank == 1)
            Kokkos::deep_copy(Kokkos::subview(all, std::make_pair(n0, n0 + extra.n)), part);
        else
            Kokkos::deep_copy(Kokkos::subview(all, std::make_pair(n0, n0 + extra.n), Kokkos::ALL), part);
    });
    rebuild();  // old pairs keep their history: new slots are past the old count
    refresh_forces();
}

std::int64_t Engine::id_limit() const
{
    return stratadem::id_limit(state_);
}

void Engine::set_body_velocity(int b, double vx, double vy)
{
    bodies_.at(b).vx = vx;
    bodies_.at(b).vy = vy;
}

int Engine::create_bonds(double tolerance, std::int64_t min_id)
{
    if (nl_.n != state_.n) rebuild();
    const int added = stratadem::create_bonds(state_, nl_, rules_, nmat_, tolerance, bonds_, min_id);
    pair_bond_ = bonds_of_pairs(state_, nl_, bonds_);
    refresh_forces();  // the next half-kick must feel the new bonds
    verify_time_step("bond creation");
    return added;
}

CriticalStep Engine::critical_step(int min_coordination, StepEstimate estimate) const
{
    if (estimate == StepEstimate::local) {
        const CriticalStep c = local_critical_step(stiffness_input());
        if (c.lambda > 0) return c;  // else nothing is within the skin of touching: the global one bounds what comes
    }
    const StiffnessInput in = stiffness_input();
    const int z = max_coordination(state_, nl_, in.pair_bond, bonds_.broken, walls_, in.nwalls);
    return stratadem::critical_step(state_, z, min_coordination, rules_host_, walls_host_);
}

StiffnessInput Engine::stiffness_input() const
{
    // pair_bond_ is refreshed at rebuilds only while there are bonds: without any it may be stale
    const View1<int> pair_bond = bonds_.count > 0 ? pair_bond_ : View1<int>();
    return {state_,  nl_, pair_bond, bonds_.broken, rules_, nmat_, walls_, static_cast<int>(walls_host_.size()),
            nl_.skin};
}

double Engine::stiffness_eigenvalue(int iterations) const
{
    return stratadem::stiffness_eigenvalue(stiffness_input(), iterations);
}

void Engine::verify_time_step(const char* when)
{
    if (!step_check_.on || !(params_.dt > 0)) return;
    const CriticalStep c = critical_step(step_check_.min_coordination, step_check_.estimate);
    ++step_check_.evaluations;
    if (step_check_.smallest == 0 || c.dt < step_check_.smallest) step_check_.smallest = c.dt;
    if (params_.dt <= c.dt) return;
    std::ostringstream msg;
    msg << "stability guard at step " << steps_ << " (t = " << time_ << " s, dt = " << params_.dt
        << " s): the time step is above the critical step " << c.dt << " s re-estimated at the " << when << " ("
        << describe(c) << "); use a smaller time.safety or time.dt";
    throw GuardError(msg.str());
}

void Engine::rebuild()
{
    Kokkos::Profiling::pushRegion("dem::rebuild");
    const NeighbourList old = nl_;  // stays intact: the workspace builds into its other arrays
    View1<int> perm;
    // history survives a rebuild, also after particles were appended (their slots come after the old ones)
    const bool same_particles = old.x_at_build.data() != nullptr && old.n <= state_.n;
    if (params_.reorder_every > 0 && rebuilds_ % params_.reorder_every == 0)
        perm = reorder_by_cell(state_, cell_size(state_, params_.skin, cutoff_scale_), nl_work_);
    build_neighbour_list(state_, params_.skin, cutoff_scale_, nl_, nl_work_);
    if (friction_) {
        // written into the spare buffer, which then holds the history: the old one is read meanwhile
        const View1<double> fresh = leading(history_spare_, nl_.npairs, "dem::tangential_history");
        if (same_particles && history_.data() != nullptr)
            remap_pair_values(match_old_pairs(old, nl_, perm, nl_work_), history_, fresh);
        else
            Kokkos::deep_copy(fresh, 0.0);
        std::swap(history_store_, history_spare_);
        history_ = fresh;
    }
    if (bonds_.count > 0) {
        pair_bond_ = bonds_of_pairs(state_, nl_, bonds_);
        break_unlisted_bonds(nl_, pair_bond_, bonds_);
    }
    fpair_ = leading(fpair_store_, nl_.npairs, "dem::pair_force");  // every entry is written before use
    refresh_block_rules();
    // walls are tested only for the particles near one: particles and walls each move less than
    // half the skin before the next rebuild, so r + skin is enough
    near_wall_ = leading(near_wall_store_, state_.n, "dem::near_wall");
    flag_near_walls(state_, walls_, static_cast<int>(walls_host_.size()), params_.skin, near_wall_);
    walls_at_build_ = walls_host_;
    ++rebuilds_;
    Kokkos::Profiling::popRegion();
    verify_time_step("neighbour-list rebuild");
}

void Engine::refresh_block_rules()
{
    block_rule_ = leading(block_rule_store_, pair_blocks(nl_.npairs), "dem::contact::block_rule");
    block_rules(state_, nl_, nmat_, params_.portable_forces, block_rule_);
}

template <bool Bonded, bool Friction> void Engine::compute_forces(double dt_increment)
{
    PairForceData d;
    d.x = state_.x;
    d.v = state_.v;
    d.radius = state_.radius;
    d.material = state_.material;
    d.pair_i = nl_.pair_i;
    d.pair_j = nl_.pair_j;
    d.rules = rules_;
    d.nmat = nmat_;
    d.block_rule = block_rule_;
    d.pair_bond = pair_bond_;
    d.bond_broken = bonds_.broken;
    d.history = history_;
    d.fpair = fpair_;
    d.dt = dt_increment;
    d.cohesion_in_cap = params_.cohesion_in_cap;
    ForceSumData s;
    s.f = state_.f;
    s.x = state_.x;
    s.radius = state_.radius;
    s.mass = state_.mass;
    s.walls = walls_;
    s.nwalls = static_cast<int>(walls_host_.size());
    s.near_wall = near_wall_;
    s.gx = params_.gx;
    s.gy = params_.gy;
    stratadem::compute_forces<Bonded, Friction>(d, s, nl_, params_.portable_forces);
}

void Engine::dispatch_forces(double dt_increment)
{
    // the instantiation is chosen here, once per step, from what the scene has
    const bool b = bonds_.count > 0;
    if (b && friction_)
        compute_forces<true, true>(dt_increment);
    else if (b)
        compute_forces<true, false>(dt_increment);
    else if (friction_)
        compute_forces<false, true>(dt_increment);
    else
        compute_forces<false, false>(dt_increment);
}

void Engine::refresh_forces()
{
    dispatch_forces(0.0);
}

void Engine::move_bodies()
{
    if (bodies_.empty()) return;
    auto& hv = body_velocity_host_;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        const double s = bodies_moving_ ? 1.0 : 0.0;
        hv(b, 0) = s * bodies_[b].vx;
        hv(b, 1) = s * bodies_[b].vy;
        bodies_[b].dx += hv(b, 0) * params_.dt;
        bodies_[b].dy += hv(b, 1) * params_.dt;
    }
    Kokkos::deep_copy(body_velocity_, hv);
    if (!bodies_moving_) return;
    bool any_wall_moves = false;
    for (auto& w : walls_host_) {
        if (w.body < 0) continue;
        const double dx = hv(w.body, 0) * params_.dt, dy = hv(w.body, 1) * params_.dt;
        w.ax += dx;
        w.bx += dx;
        w.ay += dy;
        w.by += dy;
        any_wall_moves = true;
    }
    if (any_wall_moves) copy_walls_to_device();
}

void Engine::copy_walls_to_device()
{
    for (std::size_t w = 0; w < walls_host_.size(); ++w) walls_mirror_(w) = walls_host_[w];
    Kokkos::deep_copy(walls_, walls_mirror_);
}

double Engine::wall_moved2() const
{
    double m = 0;
    for (std::size_t w = 0; w < walls_host_.size() && w < walls_at_build_.size(); ++w) {
        const double dx = walls_host_[w].ax - walls_at_build_[w].ax, dy = walls_host_[w].ay - walls_at_build_[w].ay;
        m = std::max(m, dx * dx + dy * dy);
    }
    return m;
}

void Engine::step()
{
    if (!(params_.dt > 0)) throw std::logic_error("Engine::step: time step not set");
    move_bodies();
    const double moved2 = kick_drift(state_, body_velocity_, params_.dt, params_.damping, nl_.x_at_build);
    const double half_skin = 0.5 * nl_.skin;
    if (nl_.n != state_.n || moved2 > half_skin * half_skin || wall_moved2() > half_skin * half_skin) rebuild();
    dispatch_forces(params_.dt);
    kick(state_, params_.dt, params_.damping);
    ++steps_;
    time_ += params_.dt;
    if (params_.guard_every > 0 && steps_ % params_.guard_every == 0) check_guard();
}

void Engine::run(long nsteps)
{
    for (long k = 0; k < nsteps; ++k) step();
}

void Engine::check_guard() const
{
    const int bad = first_non_finite(state_);
    auto describe = [&](int slot) {
        auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state_.id);
        auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state_.x);
        std::ostringstream os;
        os << "particle id " << id(slot) << " at (" << x(slot, 0) << ", " << x(slot, 1) << ") m";
        return os.str();
    };
    std::ostringstream msg;
    msg << "stability guard at step " << steps_ << " (t = " << time_ << " s, dt = " << params_.dt << " s): ";
    if (bad >= 0) {
        msg << "non-finite position, velocity or force of " << describe(bad)
            << "; the time step is probably above the critical step or the input is broken";
        throw GuardError(msg.str());
    }
    if (const std::string out = domain_violation(state_, params_.guard_domain); !out.empty())
        throw GuardError(msg.str() + out);
    const FastestParticle fast = fastest_particle(state_);
    if (fast.speed > params_.guard_max_speed) {
        msg << "runaway kinetic energy: " << describe(fast.slot) << " moves at " << fast.speed
            << " m/s > guard.max_speed = " << params_.guard_max_speed
            << " m/s; the time step is probably above the critical step";
        throw GuardError(msg.str());
    }
}

}  // namespace stratadem
