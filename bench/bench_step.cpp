//! \file bench_step.cpp  Whole-step throughput of the engine: Step/<model>/<N>.
//!
//! Each benchmark builds an Engine on the settled pack of bench_pack.hpp (N = 10k, 50k, 100k, 1M discs in a
//! three-wall box under gravity, damping 0.5 1/s), runs kWarmup steps, then times kStepsPerIteration calls
//! of Engine::step() per iteration. Neighbour-list rebuilds (and the reorder by cell every 10th rebuild)
//! happen inside step() when the skin is used up, so their cost is amortised into the figure.
//! Models: repulsion (normal spring only), bonded (eps_b = 0.01, bonds made at a 0.5 m tolerance after
//! settling), frictional (ks = 0.5 kn, mu = 0.6, tangential history). See docs/performance.md.
//!
//! Usage: stratadem_bench [google-benchmark flags], e.g. --benchmark_filter='Step/frictional/.*'.
//!        stratadem_bench --stratadem_profile[=frictional/50000]   (time per Kokkos kernel instead)
//!        stratadem_bench --stratadem_checksum[=50000]             (hash of the final state instead)
//!        stratadem_bench --stratadem_lammps_data=frictional/50000:PATH   (the pack for LAMMPS, bench_lammps.hpp)
//!        stratadem_bench --stratadem_run=frictional/50000 --steps=2000    (one timed run from the pack at rest)
//! The settled packs are cached in $STRATADEM_BENCH_CACHE or next to the executable.
#include "bench/bench_fault_fold.hpp"
#include "bench/bench_lammps.hpp"
#include "bench/bench_models.hpp"
#include "bench/kernel_profile.hpp"
#include "bench/step_timer.hpp"

#include "core/io/provenance.hpp"
#include "kernels/diagnostics.hpp"

#include <Kokkos_Core.hpp>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace stratadem;
using namespace stratadem::bench;

constexpr long kWarmup = 200;
constexpr long kStepsPerIteration = 200;
constexpr double kMinTime = 2.0;  // s of timed steps per benchmark (default --benchmark_min_time)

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
    const int contacts0 = touching_pairs(*engine);  // for the contact rate (the pack barely changes)
    const TimedSteps t = time_steps(st, *engine, kStepsPerIteration);
    const double seconds = t.seconds, cpu_seconds = t.cpu_seconds;
    const long steps = t.steps;
    if (steps == 0) return;
    using benchmark::Counter;
    const double nd = static_cast<double>(n);
    st.counters["particle_steps_per_s"] = Counter(nd * kStepsPerIteration, Counter::kIsIterationInvariantRate);
    st.counters["contact_steps_per_s"] =
        Counter(static_cast<double>(contacts0) * kStepsPerIteration, Counter::kIsIterationInvariantRate);
    st.counters["ns_per_particle_step"] = seconds * 1e9 / (nd * static_cast<double>(steps));
    // CPU time of this thread over the timed steps (Serial backend): the wall figure above is inflated
    // when the machine is shared; this one is not (apart from cache and memory contention).
    st.counters["cpu_ns_per_particle_step"] = cpu_seconds * 1e9 / (nd * static_cast<double>(steps));
    st.counters["contacts_per_particle"] = touching_pairs(*engine) / nd;
    st.counters["pairs_per_particle"] = engine->neighbours().npairs / nd;  // half-list entries
    st.counters["bonds_per_particle"] = intact_listed_bonds(*engine) / nd;
    st.counters["rebuilds_per_1000_steps"] =
        1000.0 * (engine->rebuild_count() - rebuilds0) / static_cast<double>(steps);
    st.counters["dt_ms"] = engine->params().dt * 1e3;
    st.counters["max_speed"] = fastest_particle(engine->state()).speed;
    st.counters["rss_MB"] = resident_megabytes();  // the whole process, the cached packs of earlier cases included
}

//! --stratadem_profile for one case: kWarmup steps, then `steps` timed kernel by kernel.
void profile_case(Model m, int n, long steps)
{
    auto engine = make_engine(m, settled_pack(n, kSeed, default_cache_dir()));
    engine->run(kWarmup);
    profile_steps(*engine, std::string("Step/") + model_name(m) + "/" + std::to_string(n), n, steps);
}

//! --stratadem_checksum: a hash of the bits of x and v after kWarmup + 2 kStepsPerIteration steps, to check
//! that a faster kernel gives the same result (the engine promises bit-identical results).
void checksum(Model m, int n)
{
    auto engine = make_engine(m, settled_pack(n, kSeed, default_cache_dir()));
    engine->run(kWarmup + 2 * kStepsPerIteration);
    const HostState h = to_host(engine->state());
    std::uint64_t hash = 1469598103934665603ull;  // FNV-1a over the ids, positions and velocities in slot order
    auto mix = [&](const void* p, std::size_t bytes) {
        const auto* c = static_cast<const unsigned char*>(p);
        for (std::size_t k = 0; k < bytes; ++k) hash = (hash ^ c[k]) * 1099511628211ull;
    };
    for (int i = 0; i < h.n; ++i) {
        mix(&h.id(i), sizeof(h.id(i)));
        for (int c = 0; c < 2; ++c) {
            mix(&h.x(i, c), sizeof(double));
            mix(&h.v(i, c), sizeof(double));
        }
    }
    std::printf("checksum Step/%s/%d after %ld steps: %016llx\n", model_name(m), n, kWarmup + 2 * kStepsPerIteration,
                static_cast<unsigned long long>(hash));
    std::fflush(stdout);
}

}  // namespace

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

    // --stratadem_lammps_data=<model>/<N>:PATH, --stratadem_run=<model>/<N> [--steps=S]: the side-by-side
    // comparison with LAMMPS (bench_lammps.hpp) instead of the benchmarks.
    std::string lammps_data, run_name;
    long run_steps = 2000;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        const auto value = [&](const char* f) { return a.substr(std::strlen(f)); };
        if (a.rfind("--stratadem_lammps_data=", 0) == 0)
            lammps_data = value("--stratadem_lammps_data=");
        else if (a.rfind("--stratadem_run=", 0) == 0)
            run_name = value("--stratadem_run=");
        else if (a.rfind("--steps=", 0) == 0)
            run_steps = std::atol(value("--steps=").c_str());
    }
    if (!lammps_data.empty() || !run_name.empty()) {
        try {
            if (!lammps_data.empty()) write_lammps_case(lammps_data);
            if (!run_name.empty()) run_case(run_name, run_steps);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "stratadem_bench: %s\n", e.what());
            return 2;
        }
        return 0;
    }

    // --stratadem_profile[=FILTER]: instead of the benchmarks, time each kernel of the cases (FaultFold/<res>
    // too) selected by FILTER (case_selected: a substring such as "frictional/50000", or "bonded/10000$"
    // for N = 10k alone), over 2 kStepsPerIteration steps.
    // --stratadem_checksum[=FILTER]: print a hash of the final state of those cases instead.
    bool profiling = false, checksums = false;
    std::string profile_filter;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        std::string flag;
        for (const char* f : {"--stratadem_profile", "--stratadem_checksum"})
            if (a.rfind(f, 0) == 0 && (a.size() == std::strlen(f) || a[std::strlen(f)] == '=')) flag = f;
        if (flag.empty()) continue;
        (flag == "--stratadem_profile" ? profiling : checksums) = true;
        if (a.size() > flag.size()) profile_filter = a.substr(flag.size() + 1);
        for (int j = k; j + 1 < argc; ++j) argv[j] = argv[j + 1];
        --argc;
        --k;
    }
    constexpr int kSizes[] = {10000, 50000, 100000, 1000000};
    constexpr Model kModels[] = {Model::repulsion, Model::bonded, Model::frictional};
    if (profiling || checksums) {
        for (int n : kSizes)
            for (Model m : kModels)
                if (case_selected(std::string(model_name(m)) + "/" + std::to_string(n), profile_filter)) {
                    if (profiling) profile_case(m, n, 2 * kStepsPerIteration);
                    if (checksums) checksum(m, n);
                }
        if (profiling) profile_fault_fold(profile_filter, 2 * kStepsPerIteration);
        return 0;
    }

    for (int n : kSizes)
        for (Model m : kModels) {
            const std::string name = std::string("Step/") + model_name(m) + "/" + std::to_string(n);
            benchmark::RegisterBenchmark(name.c_str(), BM_Step, m, n)->UseManualTime()->Unit(benchmark::kMillisecond);
        }

    register_fault_fold_benchmarks();

    // default --benchmark_min_time (a per-benchmark MinTime() would append "/min_time:..." to the names)
    std::vector<char*> args(argv, argv + argc);
    std::string min_time_flag = "--benchmark_min_time=" + std::to_string(kMinTime);
    bool has_min_time = false;
    for (int k = 1; k < argc; ++k) has_min_time |= std::string(argv[k]).rfind("--benchmark_min_time", 0) == 0;
    if (!has_min_time) args.insert(args.begin() + 1, min_time_flag.data());
    int nargs = static_cast<int>(args.size());
    benchmark::Initialize(&nargs, args.data());
    if (benchmark::ReportUnrecognizedArguments(nargs, args.data())) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
