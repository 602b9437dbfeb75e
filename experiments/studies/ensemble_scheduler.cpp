//! \file ensemble_scheduler.cpp  An ensemble's members as child processes (see ensemble_scheduler.hpp).
#include "experiments/studies/ensemble_scheduler.hpp"

#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/exit_status.hpp"
#include "experiments/runtime/progress.hpp"
#include "repro/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <thread>

namespace stratadem {

namespace fs = std::filesystem;
using Job = EnsembleJob;

double EnsembleScheduler::Durations::mean() const
{
    return n > 0 ? sum / n : NAN;
}

EnsembleScheduler::EnsembleScheduler(const EnsembleRequest& o, std::string binary, int own_total, int reused)
    : o_(o), binary_(std::move(binary)), own_total_(own_total), reused_(reused), start_(Clock::now()),
      last_line_(start_)
{
}

void EnsembleScheduler::run(std::vector<Job>& jobs)
{
    queue_.clear();
    running_.clear();
    for (Job& j : jobs)
        if (j.step == Job::run || j.step == Job::resume || j.step == Job::analyse) queue_.push_back(&j);
    to_do_ = static_cast<int>(queue_.size());
    while (!queue_.empty() || !running_.empty()) {
        start_queued();
        if (!reap_ended()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            if (std::chrono::duration<double>(Clock::now() - last_line_).count() > 300) status_line("");
        }
    }
}

//! Fills the free slots from the queue, analyses first: a finished run is measured before the next run starts.
void EnsembleScheduler::start_queued()
{
    std::stable_partition(queue_.begin(), queue_.end(), [](const Job* j) { return j->step == Job::analyse; });
    while (static_cast<int>(running_.size()) < o_.jobs && !queue_.empty()) {
        Job* j = queue_.front();
        queue_.pop_front();
        if (start(*j))
            running_.push_back(j);
        else
            finished_one(*j);
    }
}

//! Takes the members whose process has ended to their next step; whether any had.
bool EnsembleScheduler::reap_ended()
{
    bool changed = false;
    for (auto it = running_.begin(); it != running_.end();) {
        const std::optional<int> ended = poll_child((*it)->pid);
        if (!ended) {
            ++it;
            continue;
        }
        Job& j = **it;
        it = running_.erase(it);
        changed = true;
        const double secs = std::chrono::duration<double>(Clock::now() - j.started).count();
        if (j.step == Job::run || j.step == Job::resume)
            run_ended(j, *ended, secs);
        else
            analysis_ended(j, *ended);
    }
    return changed;
}

void EnsembleScheduler::run_ended(Job& j, int status, double secs)
{
    const bool resumed = j.step == Job::resume;
    if (status_is(status, ExitStatus::done) && member_state(j.dir) != MemberState::incomplete) {
        ++ran_;
        note("seed " + std::to_string(j.seed) + (resumed ? ": resumed run finished in " : ": run finished in ") +
             Progress::clock(secs));
        j.step = Job::analyse;
        queue_.push_front(&j);
    } else if (resumed && status_is(status, ExitStatus::bad_input)) {
        // no usable checkpoint (every one refused): start the member again from the beginning
        note("seed " + std::to_string(j.seed) +
             ": resume refused (exit 2: no usable checkpoint); rerunning from the start");
        std::error_code ec;
        fs::remove_all(j.dir, ec);
        j.step = Job::run;
        queue_.push_front(&j);
    } else {
        mark_failed(j, "run", status_is(status, ExitStatus::done) ? kNoChildStatus : status);
    }
}

void EnsembleScheduler::analysis_ended(Job& j, int status)
{
    if (status_is(status, ExitStatus::done) && member_state(j.dir) == MemberState::analysed) {
        ++analysed_;
        j.step = Job::done;
        finished_one(j);
    } else {
        mark_failed(j, "analyse", status_is(status, ExitStatus::done) ? kNoChildStatus : status);
    }
}

bool EnsembleScheduler::start(Job& j)
{
    std::vector<std::string> args{binary_};
    bool append = true;
    if (j.step == Job::resume) {
        args.insert(args.end(), {"run", "--resume", j.dir, "--quiet"});
    } else if (j.step == Job::run) {
        args.push_back("run");
        args.push_back(o_.scene_file);
        for (const auto& s : o_.overrides) {
            args.push_back("--set");
            args.push_back(s);
        }
        args.insert(args.end(), {"--seed", std::to_string(j.seed), "--out", j.dir, "--quiet"});
        append = false;
    } else {
        args.insert(args.end(), {"analyse", j.dir});
    }
    try {
        j.pid = start_child(args, {j.log, append, {}, true});  // a member dies with the ensemble
    } catch (const std::exception& e) {
        std::fprintf(stderr, "stratadem ensemble: error: seed %llu: %s\n", static_cast<unsigned long long>(j.seed),
                     e.what());
        j.failed_step = j.step == Job::analyse ? "analyse" : "run";
        j.step = Job::failed;
        j.exit_status = kNoChildStatus;
        return false;
    }
    j.started = Clock::now();
    if (j.first_started == Clock::time_point{}) {
        j.first_started = j.started;
        j.fresh_run = j.step == Job::run;
    }
    return true;
}

void EnsembleScheduler::mark_failed(Job& j, const char* step, int status)
{
    j.step = Job::failed;
    j.failed_step = step;
    j.exit_status = status;
    std::fprintf(stderr, "stratadem ensemble: seed %llu: %s failed (%s); log %s%s\n",
                 static_cast<unsigned long long>(j.seed), step,
                 status == kNoChildStatus ? "no finished output" : describe_status(status).c_str(), j.log.c_str(),
                 std::string(step) == "run" ? (", run log " + j.dir + "/log.txt").c_str() : "");
    finished_one(j);
}

void EnsembleScheduler::finished_one(Job& j)
{
    ++finished_;
    if (j.step == Job::done) ++done_now_;
    if (j.step == Job::done && j.first_started != Clock::time_point{}) {
        // members run from the start give the time per member for the ETA; resumed or only analysed
        // ones (shorter) count only until one of those has finished
        const double secs = std::chrono::duration<double>(Clock::now() - j.first_started).count();
        (j.fresh_run ? fresh_ : partial_).add(secs);
    }
    status_line(j.step == Job::done ? "seed " + std::to_string(j.seed) + " done" : "");
}

void EnsembleScheduler::status_line(const std::string& what)
{
    last_line_ = Clock::now();
    if (o_.quiet) return;
    const double el = std::chrono::duration<double>(last_line_ - start_).count();
    const int left = to_do_ - finished_;
    std::vector<double> ages;
    for (const Job* r : running_) ages.push_back(std::chrono::duration<double>(last_line_ - r->first_started).count());
    const double mean = fresh_.n > 0 ? fresh_.mean() : partial_.mean();
    // a queued analysis takes seconds: only queued runs count
    const int queued_runs = static_cast<int>(
        std::count_if(queue_.begin(), queue_.end(), [](const Job* q) { return q->step != Job::analyse; }));
    const double eta = eta_of_equal_jobs(mean, ages, queued_runs, o_.jobs);
    std::fprintf(stderr, "ensemble: %s%s%d/%d members done (%d reused), %d to go, elapsed %s, ETA %s\n", what.c_str(),
                 what.empty() ? "" : "; ", reused_ + done_now_, own_total_, reused_, left, Progress::clock(el).c_str(),
                 left == 0 ? "00:00:00" : Progress::clock(eta).c_str());
    std::fflush(stderr);
}

void EnsembleScheduler::note(const std::string& line)
{
    if (o_.quiet) return;
    std::fprintf(stderr, "ensemble: %s\n", line.c_str());
    std::fflush(stderr);
}

}  // namespace stratadem
