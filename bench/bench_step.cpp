//! \file bench_step.cpp  Whole-step throughput of the engine: Step/<model>/<N>.
//!
//! Each benchmark builds an Engine on the settled pack of bench_pack.hpp (N = 10k, 50k, 100k discs in a
//! three-wall box under gravity, damping 0.5 1/s), runs kWarmup steps, then times kStepsPerIteration calls
//! of Engine::step() per iteration. Neighbour-list rebuilds (and the reorder by cell every 10th rebuild)
//! happen inside step() when the skin is used up, so their cost is amortised into the figure.
//! Models: repulsion (normal spring only), bonded (eps_b = 0.01, bonds made at a 0.5 m tolerance after
//! settling), frictional (ks = 0.5 kn, mu = 0.6, tangential history). See docs/performance.md.
//!
//! Usage: stratadem_bench [google-benchmark flags], e.g. --benchmark_filter='Step/frictional/.*'.
//! The settled packs are cached in $STRATADEM_BENCH_CACHE or next to the executable.
#include "bench/bench_pack.hpp"

#include "core/provenance.hpp"
#include "kernels/diagnostics.hpp"

#include <Kokkos_Core.hpp>
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace stratadem;
using namespace stratadem::bench;

constexpr std::uint64_t kSeed = 20240501;
constexpr long kWarmup = 200;
constexpr long kStepsPerIteration = 200;
constexpr double kDamping = 0.5;        // 1/s
constexpr double kBondTolerance = 0.5;  // m

double thread_cpu_seconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

enum class Model { repulsion, bonded, frictional };

const char* model_name(Model m)
{
    switch (m) {
    case Model::repulsion: return "repulsion";
    case Model::bonded: return "bonded";
    case Model::frictional: return "frictional";
    }
    return "?";
}

PairRule rule_of(Model m)
{
    const PackRecipe rc;
    PairRule r;
    r.kn = rc.kn;
    if (m == Model::bonded) {
        r.bond = 1;
        r.eps_b = 0.01;
    } else if (m == Model::frictional) {
        r.ks = 0.5 * rc.kn;
        r.mu = 0.6;
        r.c0 = 0.0;
    }
    return r;
}

std::unique_ptr<Engine> make_engine(Model m, const SettledPack& pack)
{
    const PackRecipe rc;
    auto e = std::make_unique<Engine>(bench_params(kDamping), pack_particles(pack, rc), std::vector<PairRule>{rule_of(m)},
                                      1, box_walls(pack, rc.kn), std::vector<Body>{});
    if (m == Model::bonded) e->create_bonds(kBondTolerance);
    e->set_time_step(rc.dt_factor * e->critical_step(6).dt);  // after bonding: bonds count in Z
    return e;
}

void BM_Step(benchmark::State& st, Model model, int n)
{
    std::unique_ptr<Engine> engine;
    try {
        engine = make_engine(model, settled_pack(n, kSeed, default_cache_dir()));
        engine->run(kWarmup);
    } catch (const std::exception& e) {
        st.SkipWithError(e.what());
        return;
    }
    const int rebuilds0 = engine->rebuild_count();
    double seconds = 0, cpu_seconds = 0;
    long steps = 0;
    for (auto _ : st) {
        Kokkos::fence();
        const double c0 = thread_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        try {
            engine->run(kStepsPerIteration);
        } catch (const GuardError& e) {
            st.SkipWithError(e.what());
            break;
        }
        Kokkos::fence();
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        st.SetIterationTime(dt);
        seconds += dt;
        cpu_seconds += thread_cpu_seconds() - c0;
        steps += kStepsPerIteration;
    }
    if (steps == 0) return;
    using benchmark::Counter;
    const double nd = static_cast<double>(n);
    st.counters["particle_steps_per_s"] = Counter(nd * kStepsPerIteration, Counter::kIsIterationInvariantRate);
    st.counters["ns_per_particle_step"] = seconds * 1e9 / (nd * static_cast<double>(steps));
    // CPU time of this thread over the timed steps (Serial backend): the wall figure above is inflated
    // when the machine is shared; this one is not (apart from cache and memory contention).
    st.counters["cpu_ns_per_particle_step"] = cpu_seconds * 1e9 / (nd * static_cast<double>(steps));
    st.counters["contacts_per_particle"] = touching_pairs(*engine) / nd;
    st.counters["pairs_per_particle"] = engine->neighbours().npairs / nd;  // half-list entries
    st.counters["bonds_per_particle"] = intact_listed_bonds(*engine) / nd;
    st.counters["steps_per_rebuild"] =
        static_cast<double>(steps) / std::max(1, engine->rebuild_count() - rebuilds0);
    st.counters["dt_ms"] = engine->params().dt * 1e3;
    st.counters["max_speed"] = fastest_particle(engine->state()).speed;
}

} // namespace

int main(int argc, char** argv)
{
    Kokkos::ScopeGuard kokkos(argc, argv);
    std::string command_line;
    for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);
    std::ostringstream config;
    config << "warmup_steps = " << kWarmup << "\nsteps_per_iteration = " << kStepsPerIteration
           << "\ndamping = " << kDamping << "\nbond_tolerance = " << kBondTolerance
           << "\npack_cache = " << default_cache_dir();
    const Provenance prov = make_provenance(kSeed, "bench_step", config.str(), command_line);
    std::fputs(provenance_text(prov).c_str(), stdout);
    std::fflush(stdout);
    benchmark::AddCustomContext("git_revision", prov.git_revision);
    benchmark::AddCustomContext("kokkos_version", prov.kokkos_version);
    benchmark::AddCustomContext("kokkos_backend", prov.kokkos_backend);
    benchmark::AddCustomContext("kokkos_concurrency", std::to_string(prov.threads));

    for (int n : {10000, 50000, 100000})
        for (Model m : {Model::repulsion, Model::bonded, Model::frictional}) {
            const std::string name = std::string("Step/") + model_name(m) + "/" + std::to_string(n);
            benchmark::RegisterBenchmark(name.c_str(), BM_Step, m, n)
                ->UseManualTime()
                ->Unit(benchmark::kMillisecond);
        }

    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
