#include "experiments/runtime/stage_clock.hpp"

#include <cmath>
#include <sstream>

namespace stratadem {

void StageClock::add(const std::string& stage, double seconds, long steps)
{
    for (auto& s : stages_)
        if (s.name == stage) {
            s.seconds += seconds;
            s.steps += steps;
            return;
        }
    stages_.push_back({stage, seconds, steps});
}

std::string StageClock::summary() const
{
    double total = 0;
    for (const auto& s : stages_) total += s.seconds;
    std::ostringstream os;
    os.precision(3);
    os << "wall time by stage:";
    for (std::size_t k = 0; k < stages_.size(); ++k) {
        const Stage& s = stages_[k];
        os << (k ? "; " : " ") << s.name << " " << s.seconds << " s ("
           << std::lround(total > 0 ? 100.0 * s.seconds / total : 0.0) << "%";
        if (s.steps > 0) os << ", " << s.steps << " steps";
        os << ")";
    }
    os << "; " << total << " s in all";
    return os.str();
}

}  // namespace stratadem
