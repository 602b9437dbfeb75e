#pragma once
//! \file ensemble_scheduler.hpp  The members of one rank of an ensemble (ensemble_runner.hpp) as child
//! processes, J at a time: each runs (or resumes) and is then analysed; progress lines with an ETA.
#include "experiments/studies/ensemble_runner.hpp"

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <sys/types.h>
#include <vector>

namespace stratadem {

//! One member of this rank.
struct EnsembleJob {
    using Clock = std::chrono::steady_clock;
    int index = 0;
    std::uint64_t seed = 0;
    std::string dir, log;                                         //!< paths (under DIR)
    enum Step { run, resume, analyse, done, failed } step = run;  //!< resume: `run --resume` from a checkpoint
    pid_t pid = -1;
    Clock::time_point started;        //!< of the current step
    Clock::time_point first_started;  //!< of the member's first step in this invocation (epoch: not begun)
    bool fresh_run = false;           //!< its first step ran it from the start
    int exit_status = 0;
    std::string failed_step;
};

class EnsembleScheduler {
public:
    using Clock = EnsembleJob::Clock;
    EnsembleScheduler(const EnsembleRequest& o, std::string binary, int own_total, int reused);

    //! Runs every job to done or failed.
    void run(std::vector<EnsembleJob>& jobs);

    int ran() const { return ran_; }
    int analysed() const { return analysed_; }

private:
    void start_queued();
    bool reap_ended();
    void run_ended(EnsembleJob& j, int status, double secs);
    void analysis_ended(EnsembleJob& j, int status);
    bool start(EnsembleJob& j);
    void mark_failed(EnsembleJob& j, const char* step, int status);
    void finished_one(EnsembleJob& j);
    void status_line(const std::string& what);
    void note(const std::string& line);

    //! Wall times (s) of finished members, from their first step to done.
    struct Durations {
        int n = 0;
        double sum = 0;
        void add(double s) { ++n, sum += s; }
        double mean() const;
    };

    const EnsembleRequest& o_;
    std::string binary_;
    std::deque<EnsembleJob*> queue_;     //!< waiting members (a finished run waits here for its analysis)
    std::vector<EnsembleJob*> running_;  //!< members with a process now
    Durations fresh_, partial_;
    int own_total_, reused_;
    int to_do_ = 0, finished_ = 0, done_now_ = 0, ran_ = 0, analysed_ = 0;
    Clock::time_point start_, last_line_;
};

}  // namespace stratadem
