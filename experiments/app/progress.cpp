#include "experiments/app/progress.hpp"

#include <cmath>

namespace stratadem {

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

} // namespace stratadem
