#include "experiments/runtime/progress.hpp"

#include <algorithm>
#include <cmath>

namespace stratadem {

double eta_of_equal_jobs(double mean_s, const std::vector<double>& running_age_s, int queued, int slots)
{
    if (!(std::isfinite(mean_s) && mean_s > 0)) return NAN;
    // when each slot comes free: a running job's remaining time, 0 for an idle slot
    std::vector<double> free_at(static_cast<std::size_t>(std::max(slots, 1)), 0.0);
    for (std::size_t i = 0; i < running_age_s.size() && i < free_at.size(); ++i)
        free_at[i] = std::max(mean_s - running_age_s[i], 0.0);
    for (int q = 0; q < queued; ++q) *std::min_element(free_at.begin(), free_at.end()) += mean_s;
    return *std::max_element(free_at.begin(), free_at.end());
}

double eta_at_steady_rate(double elapsed_s, double done_at_start, double done, double total)
{
    if (!(std::isfinite(elapsed_s) && std::isfinite(done_at_start) && std::isfinite(done) && std::isfinite(total)))
        return NAN;
    if (done >= total) return 0.0;
    if (!(done > done_at_start)) return NAN;
    return elapsed_s * (total - done) / (done - done_at_start);
}

void Progress::restart()
{
    start_ = last_ = std::chrono::steady_clock::now();
    stages_.clear();
}

double Progress::elapsed() const
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::clock(double s)
{
    if (!std::isfinite(s) || s < 0) return "--:--:--";
    const long t = static_cast<long>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return buf;
}

void Progress::set_run_progress(double done, double total)
{
    if (!run_started_) {
        run_started_ = true;
        run_start_ = std::chrono::steady_clock::now();
        run_done_at_start_ = done;
    }
    run_done_ = done;
    run_total_ = total;
}

void Progress::update(const std::string& stage, double done, double total, const char* unit, long steps,
                      const std::function<ProgressState()>& state, bool force)
{
    const auto now = std::chrono::steady_clock::now();
    const StageStart& st = stages_.try_emplace(stage, StageStart{now, steps, done}).first->second;
    if (every_ <= 0) return;
    if (!force && steps == st.steps) return;  // a stage's first update has no rate yet
    if (!force && std::chrono::duration<double>(now - last_).count() < every_) return;
    last_ = now;
    const double stage_el = std::chrono::duration<double>(now - st.at).count();
    const double rate = stage_el > 0 ? (steps - st.steps) / stage_el : 0.0;
    std::string line = "[" + stage + "] ";
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.4g / %.4g %s (%.1f%%), step %ld, %.3g steps/s", done, total, unit,
                  total > 0 ? 100.0 * done / total : 100.0, steps, rate);
    line += buf;
    if (state) {
        const ProgressState s = state();
        if (s.max_speed >= 0) {
            std::snprintf(buf, sizeof buf, ", max speed %.3g m/s", s.max_speed);
            line += buf;
        }
        if (s.bonds_total > 0)
            line += ", " + std::to_string(s.bonds_broken) + " of " + std::to_string(s.bonds_total) + " bonds broken";
    }
    line += ", elapsed " + clock(elapsed()) + ", ";
    line += run_started_ ? "stage ETA " : "ETA ";
    line += clock(eta_at_steady_rate(stage_el, st.done, done, total));
    if (run_started_) {
        const double run_el = std::chrono::duration<double>(now - run_start_).count();
        line += ", run ETA " + clock(eta_at_steady_rate(run_el, run_done_at_start_, run_done_, run_total_));
    }
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
}

}  // namespace stratadem
