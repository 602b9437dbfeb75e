#pragma once
//! \file step_timer.hpp  The timed loop every step benchmark shares: `steps_per_iteration` calls of
//! Engine::step() per benchmark iteration, fenced, wall clock (manual time) and this thread's CPU time.
#include "kernels/engine.hpp"

#include <benchmark/benchmark.h>

namespace stratadem::bench {

struct TimedSteps {
    double seconds = 0;      //!< wall time of the timed steps, s
    double cpu_seconds = 0;  //!< CPU time of this thread over them, s (not inflated by other processes)
    long steps = 0;          //!< 0 when the guard stopped the first iteration (the benchmark then has an error)
};

//! Resident memory of this process now (VmRSS), MB; 0 where /proc is missing.
double resident_megabytes();

//! Runs the benchmark loop; a GuardError ends it with SkipWithError.
TimedSteps time_steps(benchmark::State& st, Engine& engine, long steps_per_iteration);

}  // namespace stratadem::bench
