#pragma once
//! \file bench_models.hpp  The bench's contact models and its cases "<model>/<N>": the engine each case
//! runs on the settled pack of bench_pack.hpp (gravity, damping 0.5 1/s, the three walls).
#include "bench/bench_pack.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace stratadem::bench {

constexpr std::uint64_t kSeed = 20240501;
constexpr double kDamping = 0.5;        // 1/s
constexpr double kBondTolerance = 0.5;  // m

//! repulsion: normal spring only; bonded: eps_b = 0.01, bonds at a 0.5 m tolerance after settling;
//! frictional: ks = 0.5 kn, mu = 0.6, tangential history.
enum class Model { repulsion, bonded, frictional };

const char* model_name(Model m);
PairRule rule_of(Model m);

//! The engine of a case on its pack, dt = dt_factor * critical_step(6) of the model.
std::unique_ptr<Engine> make_engine(Model m, const SettledPack& pack);

//! A case named "<model>/<N>", e.g. "frictional/50000".
struct Case {
    Model model = Model::repulsion;
    int n = 0;
    std::string name() const { return std::string(model_name(model)) + "/" + std::to_string(n); }
};
//! Whether the case `name` is selected by `filter` (--stratadem_profile / --stratadem_checksum): it
//! contains the filter, or, when the filter ends in '$', it ends with the rest ("bonded/10000$": 10k only).
bool case_selected(const std::string& name, const std::string& filter);

//! Parses "<model>/<N>"; throws std::invalid_argument with the accepted form.
Case parse_case(const std::string& text);

}  // namespace stratadem::bench
