#pragma once
//! \file scene_builder.hpp  SceneSpec -> a ready Engine: particles, materials and pair rules,
//! walls, bodies, kinematic particles, and the time step (auto, or checked against the critical one).
#include "core/spec/scene_spec.hpp"
#include "core/io/snapshot_io.hpp"
#include "kernels/engine.hpp"

#include <memory>
#include <functional>
#include <string>
#include <vector>

namespace stratadem {

struct Scene {
    SceneSpec spec;
    std::unique_ptr<Engine> engine;
    std::vector<std::string> material_names;
    CriticalStep critical;     //!< estimate used for the time step
    double dt = 0;             //!< s
    double build_seconds = 0;  //!< wall time the build took (a fault-fold pack's deposition), s
};

//! Engine parameters (gravity, damping, cohesion mode, neighbour and guard settings) of a scene.
EngineParams engine_params(const SceneSpec& spec);

//! Index of the material called `name`; ConfigError naming `key` if there is none.
int material_index(const SceneSpec& spec, const std::string& name, const std::string& key = "material");

//! Pair-rule table (nmat x nmat) from the materials and explicit pair rules.
std::vector<PairRule> pair_rule_table(const SceneSpec& spec);

//! Builds the engine. Throws ConfigError for problems only visible now (e.g. an explicit dt above
//! the critical step, an empty particle set).
Scene build_scene(const SceneSpec& spec);

//! Choose dt for the current configuration: safety * critical when auto; an explicit dt above the
//! critical step is refused with a ConfigError naming the key. `when` says at which stage.
void choose_time_step(Scene& scene, const std::string& when);

//! Both critical-step estimates of the current configuration, for logs: "local L s, global G s".
std::string both_estimates(const Scene& scene);

//! Layer ids by height for a generated pack: floor((y - y0) / thickness) for free particles.
void assign_layers_by_height(Engine& engine, double y0, double thickness);

//! What follows a settle in every staged run (generic, stability cases, fault fold), in its one order:
//! layer ids by height from `layer_y0` in layers `layer_thickness` thick (0: the layers stay as they
//! are), the caller's own change to the layers (`adjust_layers`, may be empty: the fault fold's top-sliver
//! merge), then, with `bond`, bonds between pairs closer than `tolerance` to touching and the time step
//! chosen again (its check labelled `label`).
struct SettledBonding {
    double layer_y0 = 0, layer_thickness = 0;  //!< m
    std::function<void()> adjust_layers;
    bool bond = false;
    double tolerance = 0;  //!< m
    const char* label = "after_settle";
};

//! Returns the bonds made, or -1 without `bond` (none made, dt unchanged).
int layer_and_bond(Scene& scene, const SettledBonding& step);

//! The end of a generic scene's settle stage ([stages], docs/scenes.md), the one owner of its order: a
//! generated pack with layer_thickness > 0 gets its layer ids by height; then, with bond_at = "after_settle",
//! the bonds are made and the time step is chosen again. Returns the bonds made, or -1 when bond_at is not
//! "after_settle" (none made, dt unchanged). Used by the generic run and the stability study's cases.
int finish_generic_settle(Scene& scene);

//! Host frame of the current engine state, for snapshots.
Frame frame_of(const Scene& scene, const std::string& label);

}  // namespace stratadem
