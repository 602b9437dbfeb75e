//! \file step_timer.cpp  The shared timed loop of the step benchmarks.
#include "bench/step_timer.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <ctime>
#include <fstream>
#include <string>

namespace stratadem::bench {
namespace {

double thread_cpu_seconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

double resident_megabytes()
{
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmRSS:") {
            double kb = 0;
            status >> kb;
            return kb / 1024.0;
        }
        std::getline(status, key);
    }
    return 0.0;
}

TimedSteps time_steps(benchmark::State& st, Engine& engine, long steps_per_iteration)
{
    TimedSteps t;
    for (auto _ : st) {
        Kokkos::fence();
        const double c0 = thread_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        try {
            engine.run(steps_per_iteration);
        } catch (const GuardError& e) {
            st.SkipWithError(e.what());
            break;
        }
        Kokkos::fence();
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        st.SetIterationTime(dt);
        t.seconds += dt;
        t.cpu_seconds += thread_cpu_seconds() - c0;
        t.steps += steps_per_iteration;
    }
    return t;
}

}  // namespace stratadem::bench
