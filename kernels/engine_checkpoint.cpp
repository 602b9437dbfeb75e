//! \file engine_checkpoint.cpp  Engine::save / Engine::restore: every array and counter that the next
//! step reads, copied verbatim, so a restored engine continues bit-identically (only two lookups derived
//! from what is saved are recomputed: pair_bond's intact bonds and the blocks' shared rules).
#include "kernels/engine.hpp"

#include <stdexcept>
#include <type_traits>

namespace stratadem {
namespace {

void put_array(Checkpoint& c, const std::string& k, std::vector<double> v)
{
    c.f64[k] = std::move(v);
}
void put_array(Checkpoint& c, const std::string& k, std::vector<int> v)
{
    c.i32[k] = std::move(v);
}
void put_array(Checkpoint& c, const std::string& k, std::vector<std::int64_t> v)
{
    c.i64[k] = std::move(v);
}
const std::vector<double>& get_array(const Checkpoint& c, const std::string& k, double*)
{
    return c.f64s(k);
}
const std::vector<int>& get_array(const Checkpoint& c, const std::string& k, int*)
{
    return c.i32s(k);
}
const std::vector<std::int64_t>& get_array(const Checkpoint& c, const std::string& k, std::int64_t*)
{
    return c.i64s(k);
}

//! Saves a View (rank 1, or n x 2) as a flat array plus whether it was allocated at all (some code
//! tests data() != nullptr, so an empty View and a 0-length one must come back as they were).
template <class V> void save_view(Checkpoint& c, const std::string& k, const V& v)
{
    using T = typename V::non_const_value_type;
    c.put(k + ".allocated", v.data() != nullptr);
    std::vector<T> out;
    if (v.data() != nullptr) {
        auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
        out.assign(h.data(), h.data() + h.span());
    }
    put_array(c, k, std::move(out));
}

template <class V> void restore_view(const Checkpoint& c, const std::string& k, V& v, const char* label)
{
    using T = typename V::non_const_value_type;
    if (!c.flag(k + ".allocated")) {
        v = V();
        return;
    }
    const std::vector<T>& data = get_array(c, k, static_cast<T*>(nullptr));
    constexpr std::size_t cols = V::rank == 1 ? 1 : 2;
    if (data.size() % cols != 0) throw std::runtime_error("checkpoint '" + c.source + "': entry '" + k + "' is ragged");
    v = V(std::string(label), data.size() / cols);
    auto h = Kokkos::create_mirror_view(v);
    std::copy(data.begin(), data.end(), h.data());
    Kokkos::deep_copy(v, h);
}

std::vector<double> wall_numbers(const std::vector<WallSegment>& walls)
{
    std::vector<double> out;
    for (const auto& w : walls) out.insert(out.end(), {w.ax, w.ay, w.bx, w.by, w.kn, static_cast<double>(w.body)});
    return out;
}

std::vector<WallSegment> walls_of(const std::vector<double>& v)
{
    std::vector<WallSegment> out;
    for (std::size_t k = 0; k + 5 < v.size(); k += 6)
        out.push_back({v[k], v[k + 1], v[k + 2], v[k + 3], v[k + 4], static_cast<int>(v[k + 5])});
    return out;
}

}  // namespace

void Engine::save(Checkpoint& c) const
{
    const EngineParams& p = params_;
    c.f64["engine.params"] = {p.gx, p.gy, p.damping, p.dt, p.skin, p.guard_max_speed};
    c.i32["engine.params.int"] = {p.cohesion_in_cap ? 1 : 0, p.reorder_every, p.guard_every};
    c.put("engine.nmat", nmat_);
    c.put("engine.friction", friction_);
    c.put("engine.cutoff_scale", cutoff_scale_);
    c.put("engine.bodies_moving", bodies_moving_);
    c.put("engine.steps", static_cast<std::int64_t>(steps_));
    c.put("engine.time", time_);
    c.put("engine.rebuilds", rebuilds_);
    const StepCheck& k = step_check_;
    c.i32["engine.step_check"] = {k.on ? 1 : 0, static_cast<int>(k.estimate), k.min_coordination};
    c.put("engine.step_check.evaluations", static_cast<std::int64_t>(k.evaluations));
    c.put("engine.step_check.smallest", k.smallest);

    c.put("engine.state.n", state_.n);
    State s = state_;  // shallow: for_each_array wants a mutable reference
    for_each_array(
        s, [&](auto& view, const char* label) { save_view(c, std::string("engine.state.") + (label + 5), view); });

    c.i32["engine.nl.counts"] = {nl_.n, nl_.nnz, nl_.npairs};
    c.f64["engine.nl.lengths"] = {nl_.skin, nl_.cutoff_scale, nl_.cell};
    save_view(c, "engine.nl.row_offset", nl_.row_offset);
    save_view(c, "engine.nl.upper_start", nl_.upper_start);
    save_view(c, "engine.nl.neighbour", nl_.neighbour);
    save_view(c, "engine.nl.slot_pair", nl_.slot_pair);
    save_view(c, "engine.nl.pair_i", nl_.pair_i);
    save_view(c, "engine.nl.pair_j", nl_.pair_j);
    save_view(c, "engine.nl.x_at_build", nl_.x_at_build);

    c.put("engine.bonds.count", bonds_.count);
    save_view(c, "engine.bonds.a", bonds_.a);
    save_view(c, "engine.bonds.b", bonds_.b);
    save_view(c, "engine.bonds.broken", bonds_.broken);
    save_view(c, "engine.bonds.offset", bonds_.offset);

    save_view(c, "engine.history", history_);
    save_view(c, "engine.pair_bond", pair_bond_);
    save_view(c, "engine.near_wall", near_wall_);
    save_view(c, "engine.pair_force", fpair_);
    save_view(c, "engine.body_velocity", body_velocity_);

    c.f64["engine.walls"] = wall_numbers(walls_host_);
    c.f64["engine.walls_at_build"] = wall_numbers(walls_at_build_);
    std::vector<double> bodies;
    for (const Body& b : bodies_) bodies.insert(bodies.end(), {b.vx, b.vy, b.dx, b.dy});
    c.f64["engine.bodies"] = bodies;
}

void Engine::restore(const Checkpoint& c)
{
    const auto mismatch = [&](const std::string& what) {
        throw std::runtime_error("checkpoint '" + c.source + "' does not match this scene: " + what);
    };
    if (c.int32("engine.nmat") != nmat_) mismatch("another number of materials");
    if (c.flag("engine.friction") != friction_) mismatch("friction differs");
    if (c.real("engine.cutoff_scale") != cutoff_scale_) mismatch("another largest bond breaking strain");
    const auto& walls = c.f64s("engine.walls");
    if (walls.size() != 6 * walls_host_.size()) mismatch("another number of walls");
    const auto& bodies = c.f64s("engine.bodies");
    if (bodies.size() != 4 * bodies_.size()) mismatch("another number of bodies");

    const auto& pf = c.f64s("engine.params");
    const auto& pi = c.i32s("engine.params.int");
    if (pf.size() != 6 || pi.size() != 3) mismatch("engine parameters of another version");
    params_.gx = pf[0], params_.gy = pf[1], params_.damping = pf[2], params_.dt = pf[3], params_.skin = pf[4];
    params_.guard_max_speed = pf[5];
    params_.cohesion_in_cap = pi[0] != 0, params_.reorder_every = pi[1], params_.guard_every = pi[2];
    bodies_moving_ = c.flag("engine.bodies_moving");
    steps_ = static_cast<long>(c.int64("engine.steps"));
    time_ = c.real("engine.time");
    rebuilds_ = c.int32("engine.rebuilds");
    step_check_ = StepCheck{};  // checkpoints written before the re-estimate existed: no check
    if (c.has("engine.step_check")) {
        const auto& k = c.i32s("engine.step_check");
        if (k.size() != 3 || k[1] < 0 || k[1] > 1) mismatch("time-step check of another version");
        step_check_.on = k[0] != 0;
        step_check_.estimate = static_cast<StepEstimate>(k[1]);
        step_check_.min_coordination = k[2];
        step_check_.evaluations = static_cast<long>(c.int64("engine.step_check.evaluations"));
        step_check_.smallest = c.real("engine.step_check.smallest");
    }

    State s;
    for_each_array(s, [&](auto& view, const char* label) {
        restore_view(c, std::string("engine.state.") + (label + 5), view, label);
    });
    s.n = c.int32("engine.state.n");
    for_each_array(s, [&](auto& view, const char* label) {
        if (static_cast<int>(view.extent(0)) != s.n) mismatch(std::string("array ") + label + " is not of length n");
    });
    state_ = s;

    const auto& counts = c.i32s("engine.nl.counts");
    const auto& lengths = c.f64s("engine.nl.lengths");
    if (counts.size() != 3 || lengths.size() != 3) mismatch("neighbour list of another version");
    NeighbourList nl;
    nl.n = counts[0], nl.nnz = counts[1], nl.npairs = counts[2];
    nl.skin = lengths[0], nl.cutoff_scale = lengths[1], nl.cell = lengths[2];
    restore_view(c, "engine.nl.row_offset", nl.row_offset, "dem::neigh::row_offset");
    restore_view(c, "engine.nl.upper_start", nl.upper_start, "dem::neigh::upper_start");
    restore_view(c, "engine.nl.neighbour", nl.neighbour, "dem::neigh::neighbour");
    restore_view(c, "engine.nl.slot_pair", nl.slot_pair, "dem::neigh::slot_pair");
    restore_view(c, "engine.nl.pair_i", nl.pair_i, "dem::neigh::pair_i");
    restore_view(c, "engine.nl.pair_j", nl.pair_j, "dem::neigh::pair_j");
    restore_view(c, "engine.nl.x_at_build", nl.x_at_build, "dem::neigh::x_at_build");
    nl_ = nl;

    Bonds b;
    b.count = c.int32("engine.bonds.count");
    restore_view(c, "engine.bonds.a", b.a, "dem::bond::a");
    restore_view(c, "engine.bonds.b", b.b, "dem::bond::b");
    restore_view(c, "engine.bonds.broken", b.broken, "dem::bond::broken");
    restore_view(c, "engine.bonds.offset", b.offset, "dem::bond::offset");
    bonds_ = b;

    restore_view(c, "engine.history", history_, "dem::tangential_history");
    restore_view(c, "engine.pair_bond", pair_bond_, "dem::bond::of_pair");
    // a checkpoint of an older revision may list broken bonds there: the pair kernel now trusts it
    if (bonds_.count > 0) pair_bond_ = bonds_of_pairs(state_, nl_, bonds_);
    restore_view(c, "engine.near_wall", near_wall_, "dem::near_wall");
    restore_view(c, "engine.pair_force", fpair_, "dem::pair_force");
    refresh_block_rules();
    restore_view(c, "engine.body_velocity", body_velocity_, "dem::body_velocity");
    body_velocity_host_ = Kokkos::create_mirror_view(body_velocity_);

    walls_host_ = walls_of(walls);
    walls_at_build_ = walls_of(c.f64s("engine.walls_at_build"));
    copy_walls_to_device();
    for (std::size_t k = 0; k < bodies_.size(); ++k)
        bodies_[k] = {bodies[4 * k], bodies[4 * k + 1], bodies[4 * k + 2], bodies[4 * k + 3]};
}

}  // namespace stratadem
