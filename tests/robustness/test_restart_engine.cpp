// Checkpoint and restart of the engine itself: 2N steps in one go and N steps, a checkpoint through
// an HDF5 file, a fresh engine restored from it and N more steps end in the same state bit for bit
// (particles in their slot order, contact history, bonds and their flags, neighbour list, walls,
// bodies, counters). The scene is a generic one: a bonded block with friction under gravity, squeezed
// by a moving wall until bonds break, reordered at every rebuild, so each of those arrays matters.
#include "core/io/checkpoint_io.hpp"
#include "core/io/provenance.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "kernels/bonds.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace stratadem {
namespace {

using testing::TempDir;

const std::string kScene = "tests/data/restart_block.toml";

Scene make_scene(StepEstimate estimate = StepEstimate::global)
{
    SceneSpec spec = read_scene(testing::source_path(kScene));
    spec.time.estimate = estimate;
    Scene s = build_scene(spec);
    s.engine->set_bodies_moving(true);
    return s;
}

//! Host copy of any View as a flat vector (empty for an unallocated View).
template <class V> std::vector<typename V::non_const_value_type> flat(const V& v)
{
    if (v.data() == nullptr) return {};
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return {h.data(), h.data() + h.span()};
}

//! Every array and counter of two engines that differs bitwise (empty: identical).
std::vector<std::string> differences(const Engine& a, const Engine& b)
{
    std::vector<std::string> out;
    auto check = [&](bool same, const std::string& name) {
        if (!same) out.push_back(name);
    };
    using testing::same_bits;
    State sa = a.state(), sb = b.state();
    check(sa.n == sb.n, "n");
    const std::vector<std::pair<const char*, std::pair<std::vector<double>, std::vector<double>>>> reals = {
        {"x", {flat(sa.x), flat(sb.x)}},
        {"v", {flat(sa.v), flat(sb.v)}},
        {"f", {flat(sa.f), flat(sb.f)}},
        {"radius", {flat(sa.radius), flat(sb.radius)}},
        {"mass", {flat(sa.mass), flat(sb.mass)}},
        {"history", {flat(a.tangential_history()), flat(b.tangential_history())}},
        {"pair_force", {flat(a.pair_forces()), flat(b.pair_forces())}},
        {"x_at_build", {flat(a.neighbours().x_at_build), flat(b.neighbours().x_at_build)}},
    };
    for (const auto& [name, ab] : reals) check(same_bits(ab.first, ab.second), name);
    check(same_bits(flat(sa.id), flat(sb.id)), "id");
    check(same_bits(flat(sa.layer), flat(sb.layer)), "layer");
    check(same_bits(flat(sa.body), flat(sb.body)), "body");
    check(same_bits(flat(a.neighbours().pair_i), flat(b.neighbours().pair_i)), "pair_i");
    check(same_bits(flat(a.neighbours().pair_j), flat(b.neighbours().pair_j)), "pair_j");
    check(same_bits(flat(a.pair_bond()), flat(b.pair_bond())), "pair_bond");
    check(same_bits(flat(a.bonds().broken), flat(b.bonds().broken)), "bond_broken");
    check(same_bits(flat(a.bonds().a), flat(b.bonds().a)), "bond_a");
    check(a.step_count() == b.step_count(), "steps");
    const double ta = a.time(), tb = b.time();
    check(std::memcmp(&ta, &tb, sizeof(double)) == 0, "time");
    check(a.rebuild_count() == b.rebuild_count(), "rebuilds");
    const StepCheck &ca = a.time_step_check(), &cb = b.time_step_check();
    check(ca.on == cb.on && ca.estimate == cb.estimate && ca.min_coordination == cb.min_coordination &&
              ca.evaluations == cb.evaluations && std::memcmp(&ca.smallest, &cb.smallest, sizeof(double)) == 0,
          "time-step check");
    std::vector<double> wa, wb;  // field by field: WallSegment has padding
    for (const auto& w : a.walls()) wa.insert(wa.end(), {w.ax, w.ay, w.bx, w.by, w.kn, double(w.body)});
    for (const auto& w : b.walls()) wb.insert(wb.end(), {w.ax, w.ay, w.bx, w.by, w.kn, double(w.body)});
    check(same_bits(wa, wb), "walls");
    check(a.bodies().size() == b.bodies().size() &&
              std::memcmp(a.bodies().data(), b.bodies().data(), a.bodies().size() * sizeof(Body)) == 0,
          "bodies");
    return out;
}

int nonzero(const std::vector<double>& v)
{
    int n = 0;
    for (double x : v) n += x != 0.0;
    return n;
}

//! The scene run 2n steps in one go, and the checkpoint of a second run of it after n steps.
struct TwoRuns {
    Scene whole;
    Checkpoint at_n;
    int rebuilds_at_n = 0, broken_at_n = 0;
};

TwoRuns two_runs(long n, StepEstimate estimate = StepEstimate::global)
{
    TwoRuns r;
    r.whole = make_scene(estimate);
    r.whole.engine->run(2 * n);
    Scene first = make_scene(estimate);
    first.engine->run(n);
    first.engine->save(r.at_n);
    r.rebuilds_at_n = first.engine->rebuild_count();
    r.broken_at_n = count_broken(first.engine->bonds());
    return r;
}

TEST(RestartEngine, TwoNStepsEqualNStepsCheckpointRestartNSteps)
{
    const long n = 1200;
    const TwoRuns r = two_runs(n);
    TempDir dir("stratadem-restart");
    const std::string file = dir / "ckpt.h5";
    write_checkpoint(file, r.at_n, make_provenance(1, "restart_block", "", "test"));

    Scene second = make_scene();  // built afresh (a new pack, new bonds), then overwritten by the file
    second.engine->restore(read_checkpoint(file));
    second.engine->run(n);

    // the run is not trivial: it rebuilt, broke bonds, carries friction history, moved the wall
    const Engine& whole = *r.whole.engine;
    ASSERT_GT(whole.rebuild_count(), r.rebuilds_at_n + 2);
    ASSERT_GT(count_broken(whole.bonds()), r.broken_at_n);
    ASSERT_GT(nonzero(flat(whole.tangential_history())), 10);
    ASSERT_LT(whole.walls()[2].ax, 120.0 - 1.0);

    const auto diff = differences(whole, *second.engine);
    EXPECT_TRUE(diff.empty()) << "differ after restart: " << ::testing::PrintToString(diff);
}

TEST(RestartEngine, LocalEstimateAndItsRebuildChecksRestartBitIdentically)
{
    const long n = 1200;
    const TwoRuns r = two_runs(n, StepEstimate::local);
    Scene second = make_scene(StepEstimate::local);
    second.engine->restore(r.at_n);
    second.engine->run(n);
    const Engine& whole = *r.whole.engine;
    EXPECT_EQ(whole.time_step_check().estimate, StepEstimate::local);
    ASSERT_GT(whole.time_step_check().evaluations, r.rebuilds_at_n) << "the step is re-estimated at every rebuild";
    EXPECT_GT(whole.time_step_check().smallest, whole.params().dt);
    const auto diff = differences(whole, *second.engine);
    EXPECT_TRUE(diff.empty()) << "differ after restart: " << ::testing::PrintToString(diff);
}

TEST(RestartEngine, EverySavedArrayMatters)
{
    // the comparison can fail: a checkpoint with one array changed continues differently
    const long n = 300;
    const TwoRuns r = two_runs(n);
    const Checkpoint& saved = r.at_n;
    ASSERT_GT(nonzero(saved.f64s("engine.history")), 0);

    const std::vector<std::pair<std::string, std::function<void(Checkpoint&)>>> changes = {
        {"none", [](Checkpoint&) {}},
        {"history zeroed",
         [](Checkpoint& c) { std::fill(c.f64["engine.history"].begin(), c.f64["engine.history"].end(), 0.0); }},
        {"one velocity", [](Checkpoint& c) { c.f64["engine.state.v"][7] += 1e-9; }},
        {"one bond broken",
         [](Checkpoint& c) {
             auto& br = c.i32["engine.bonds.broken"];
             *std::find(br.begin(), br.end(), 0) = 1;
         }},
        {"forces zeroed",
         [](Checkpoint& c) { std::fill(c.f64["engine.state.f"].begin(), c.f64["engine.state.f"].end(), 0.0); }},
        {"moving wall", [](Checkpoint& c) { c.f64["engine.walls"][2 * 6] += 1e-9; }},
        {"body velocity", [](Checkpoint& c) { c.f64["engine.bodies"][0] *= 0.5; }},
    };
    for (const auto& [what, change] : changes) {
        Checkpoint c = saved;
        change(c);
        Scene s = make_scene();
        s.engine->restore(c);
        s.engine->run(n);
        const auto diff = differences(*r.whole.engine, *s.engine);
        EXPECT_EQ(diff.empty(), what == "none") << what << ": " << ::testing::PrintToString(diff);
    }
}

TEST(RestartEngine, RestoreIntoAnotherSceneIsRefused)
{
    Scene s = make_scene();
    Checkpoint c;
    s.engine->save(c);
    c.source = "ckpt.h5";
    c.f64["engine.walls"].resize(6 * 2);  // as if the scene had two walls
    Scene t = make_scene();
    try {
        t.engine->restore(c);
        FAIL() << "a checkpoint of another scene was accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("another number of walls"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace stratadem
