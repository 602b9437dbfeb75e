#pragma once
//! \file progress.hpp  A one-line progress report for long runs: done/total, rate, elapsed, ETA.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace stratadem {

//! Seconds until a batch of jobs that each take about `mean_s` ends, `slots` at a time: the running ones
//! (ages `running_age_s`, each with max(mean_s - age, 0) left) and then `queued` more, each started on the
//! first slot to come free. NaN when mean_s is not a positive finite number; 0 with nothing left.
double eta_of_equal_jobs(double mean_s, const std::vector<double>& running_age_s, int queued, int slots);

class Progress {
public:
    //! every_s: wall seconds between lines (0 = silent). out: where lines go (stderr by default).
    explicit Progress(double every_s, std::FILE* out = stderr) : every_(every_s), out_(out) { restart(); }
    void restart()
    {
        start_ = last_ = std::chrono::steady_clock::now();
        steps_at_start_ = -1;
    }
    //! Report `stage`, progress `done` of `total` (in `unit`), at `steps` steps; prints at most every every_s.
    void update(const std::string& stage, double done, double total, const char* unit, long steps, bool force = false);
    //! Seconds since restart().
    double elapsed() const;
    static std::string clock(double seconds);

private:
    double every_;
    std::FILE* out_;
    std::chrono::steady_clock::time_point start_, last_;
    long steps_at_start_ = -1;
};

}  // namespace stratadem
