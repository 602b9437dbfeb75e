#pragma once
//! \file stage_clock.hpp  Where a long run spends its wall time: seconds and engine steps per named
//! stage (settle, fault steps, growth deposition, snapshots, ...), summed over the process, as a log line.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

class StageClock {
public:
    //! Adds `seconds` and `steps` to `stage` (stages are listed in the order first seen).
    void add(const std::string& stage, double seconds, long steps = 0);
    //! "wall time by stage: settle 812 s (61%, 93458 steps), fault steps ...; 1332 s in all".
    std::string summary() const;

    //! Times one stretch of work: on destruction, adds to `stage` the wall time and steps since
    //! construction, less those of the scopes opened inside it (each stage counts only its own time).
    template <class StepCount> class Scope {
    public:
        Scope(StageClock& clock, std::string stage, StepCount steps_now)
            : clock_(clock), stage_(std::move(stage)), steps_now_(steps_now), steps0_(steps_now()),
              t0_(std::chrono::steady_clock::now())
        {
            clock_.open_.push_back({});
        }
        ~Scope()
        {
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
            const long n = steps_now_() - steps0_;
            const Stage inner = clock_.open_.back();
            clock_.open_.pop_back();
            clock_.add(stage_, s - inner.seconds, n - inner.steps);
            if (!clock_.open_.empty()) {
                clock_.open_.back().seconds += s;
                clock_.open_.back().steps += n;
            }
        }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

    private:
        StageClock& clock_;
        std::string stage_;
        StepCount steps_now_;
        long steps0_;
        std::chrono::steady_clock::time_point t0_;
    };

private:
    struct Stage {
        std::string name;
        double seconds = 0;
        long steps = 0;
    };
    std::vector<Stage> stages_;
    std::vector<Stage> open_;  //!< per open Scope: time and steps of the scopes inside it so far
};

//! A StageClock::Scope for `stage` (the type of the step counter deduced).
template <class StepCount>
StageClock::Scope<StepCount> time_stage(StageClock& clock, std::string stage, StepCount steps_now)
{
    return StageClock::Scope<StepCount>(clock, std::move(stage), steps_now);
}

}  // namespace stratadem
