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

void Progress::update(const std::string& stage, double done, double total, const char* unit, long steps, bool force)
{
    if (steps_at_start_ < 0) steps_at_start_ = steps;
    if (every_ <= 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < every_) return;
    last_ = now;
    const double el = elapsed();
    const double rate = el > 0 ? (steps - steps_at_start_) / el : 0.0;
    const double eta = done > 0 ? el * (total - done) / done : NAN;
    std::fprintf(out_, "[%s] %.4g / %.4g %s (%.1f%%), step %ld, %.3g steps/s, elapsed %s, ETA %s\n", stage.c_str(),
                 done, total, unit, total > 0 ? 100.0 * done / total : 100.0, steps, rate, clock(el).c_str(),
                 clock(eta).c_str());
    std::fflush(out_);
}

}  // namespace stratadem
