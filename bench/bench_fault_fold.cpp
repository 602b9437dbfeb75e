//! \file bench_fault_fold.cpp  FaultFold/<resolution> (see bench_fault_fold.hpp).
#include "bench/bench_fault_fold.hpp"

#include "bench/bench_models.hpp"
#include "bench/bench_pack.hpp"
#include "bench/fault_fold_state.hpp"
#include "bench/kernel_profile.hpp"
#include "bench/step_timer.hpp"
#include "kernels/diagnostics.hpp"

#include <benchmark/benchmark.h>

#include <memory>

namespace stratadem::bench {
namespace {

constexpr long kWarmup = 200;
constexpr long kStepsPerIteration = 200;
const char* const kResolutions[] = {"coarse", "medium", "paper"};

void BM_FaultFold(benchmark::State& st, const std::string& resolution)
{
    Scene scene;
    try {
        scene = fault_fold_state(resolution, default_cache_dir());
        scene.engine->run(kWarmup);
    } catch (const std::exception& e) {
        st.SkipWithError(e.what());
        return;
    }
    Engine& e = *scene.engine;
    const int rebuilds0 = e.rebuild_count();
    const TimedSteps t = time_steps(st, e, kStepsPerIteration);
    if (t.steps == 0) return;
    using benchmark::Counter;
    const double elements = count_free(e.state()), particles = e.state().n;
    const double per_step = 1e9 / static_cast<double>(t.steps);
    st.counters["elements"] = elements;
    st.counters["particles"] = particles;  // elements + the kinematic basement discs
    st.counters["element_steps_per_s"] = Counter(elements * kStepsPerIteration, Counter::kIsIterationInvariantRate);
    st.counters["ns_per_element_step"] = t.seconds * per_step / elements;
    st.counters["cpu_ns_per_element_step"] = t.cpu_seconds * per_step / elements;
    st.counters["ns_per_particle_step"] = t.seconds * per_step / particles;
    st.counters["steps_per_m_slip"] = 1.0 / (scene.spec.fault_fold.slip_rate * e.params().dt);
    st.counters["pairs_per_particle"] = e.neighbours().npairs / particles;
    st.counters["bonds_per_particle"] = intact_listed_bonds(e) / particles;
    st.counters["rebuilds_per_1000_steps"] = 1000.0 * (e.rebuild_count() - rebuilds0) / static_cast<double>(t.steps);
    st.counters["dt_ms"] = e.params().dt * 1e3;
    // the two critical-step estimates of this state (kernels/time_step.hpp), after the timed steps
    const double global = e.critical_step(scene.spec.time.min_coordination, StepEstimate::global).dt;
    const double local = e.critical_step(scene.spec.time.min_coordination, StepEstimate::local).dt;
    st.counters["critical_global_ms"] = global * 1e3;
    st.counters["critical_local_ms"] = local * 1e3;
}

}  // namespace

void register_fault_fold_benchmarks()
{
    for (const char* res : kResolutions)
        benchmark::RegisterBenchmark((std::string("FaultFold/") + res).c_str(), BM_FaultFold, std::string(res))
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
}

void profile_fault_fold(const std::string& filter, long steps)
{
    for (const char* res : kResolutions) {
        const std::string name = std::string("FaultFold/") + res;
        if (!case_selected(name, filter)) continue;
        Scene scene = fault_fold_state(res, default_cache_dir());
        scene.engine->run(kWarmup);
        profile_steps(*scene.engine, name, count_free(scene.engine->state()), steps);
    }
}

}  // namespace stratadem::bench
