#pragma once
//! \file progress.hpp  A one-line progress report for long runs: done/total, rate, the state of the model
//! (largest speed, broken bonds), elapsed time, and the ETA of the stage and of the whole run.
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace stratadem {

//! Seconds until a batch of jobs that each take about `mean_s` ends, `slots` at a time: the running ones
//! (ages `running_age_s`, each with max(mean_s - age, 0) left) and then `queued` more, each started on the
//! first slot to come free. NaN when mean_s is not a positive finite number; 0 with nothing left.
double eta_of_equal_jobs(double mean_s, const std::vector<double>& running_age_s, int queued, int slots);

//! Seconds left at a steady rate: `elapsed_s` took the progress from `done_at_start` to `done`; NaN until
//! some progress was made (or when the arguments are not finite), 0 when done >= total.
double eta_at_steady_rate(double elapsed_s, double done_at_start, double done, double total);

//! The model's state on a progress line. Read only when a line is printed.
struct ProgressState {
    double max_speed = -1;                   //!< m/s; < 0: not shown
    long bonds_broken = 0, bonds_total = 0;  //!< shown when bonds_total > 0
};

class Progress {
public:
    //! every_s: wall seconds between lines (0 = silent). out: where lines go (stderr by default).
    explicit Progress(double every_s, std::FILE* out = stderr) : every_(every_s), out_(out) { restart(); }
    //! The elapsed time counts from now, and every stage starts again at its next update.
    void restart();
    //! The stage `name` (e.g. each growth settle) counts its rate and its ETA from its next update.
    void start_stage(const std::string& name) { stages_.erase(name); }
    //! The whole run's progress, `done` of `total` in the run's own measure (m of slip, s of model time).
    //! Its ETA is the wall time since the first call, taken to go on at the same rate (stages included that
    //! do not advance the measure, such as growth settles). Until the first call no run ETA is shown.
    void set_run_progress(double done, double total);
    //! Report `stage`, progress `done` of `total` (in `unit`), at `steps` steps; prints at most every every_s.
    //! A stage's rate and ETA count from its first update (so a resumed stage is not taken to have done
    //! its earlier part in no time). `state` is called only when a line is printed.
    void update(const std::string& stage, double done, double total, const char* unit, long steps,
                const std::function<ProgressState()>& state = {}, bool force = false);
    //! Seconds since restart().
    double elapsed() const;
    static std::string clock(double seconds);

private:
    using TimePoint = std::chrono::steady_clock::time_point;
    struct StageStart {
        TimePoint at;
        long steps;
        double done;
    };
    double every_;
    std::FILE* out_;
    TimePoint start_, last_, run_start_;
    std::map<std::string, StageStart> stages_;
    bool run_started_ = false;
    double run_done_at_start_ = 0, run_done_ = 0, run_total_ = 0;
};

}  // namespace stratadem
