//! \file breach.cpp  Breaching displacement with a minimum step and persistence (see breach.hpp).
#include "repro/breach.hpp"

#include <algorithm>

namespace stratadem {
namespace {

//! True when flag[k] holds and so does every flag of the next `persist` entries (at least one of them
//! must exist when persist > 0).
bool persists(const std::vector<bool>& flag, std::size_t k, int persist)
{
    if (!flag[k]) return false;
    if (persist <= 0) return true;
    const std::size_t end = std::min(flag.size(), k + 1 + static_cast<std::size_t>(persist));
    if (k + 1 >= end) return false;
    for (std::size_t j = k + 1; j < end; ++j)
        if (!flag[j]) return false;
    return true;
}

}  // namespace

int first_persistent(const std::vector<bool>& flag, int persist)
{
    for (std::size_t k = 0; k < flag.size(); ++k)
        if (persists(flag, k, persist)) return static_cast<int>(k);
    return -1;
}

BreachResult find_breach(const std::vector<BreachSample>& s, const BreachCriterion& c)
{
    BreachResult r;
    std::vector<bool> split(s.size()), step(s.size()), torn_top(s.size());
    r.evidence.resize(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
        step[k] = s[k].offset && s[k].jump_m >= c.min_offset_m;
        torn_top[k] = step[k] && s[k].ends_apart;
        r.evidence[k] = step[k] && s[k].torn_through;  // stepped, and torn through the top of the cover
        split[k] = s[k].disconnected;
        if (s[k].offset && !(r.first_offset_m == r.first_offset_m)) r.first_offset_m = s[k].slip_m;
    }
    for (std::size_t k = 0; k < s.size(); ++k) {
        const bool confirmed = persists(r.evidence, k, c.persist);
        if (confirmed && r.index < 0) {
            r.index = static_cast<int>(k);
            r.slip_m = s[k].slip_m;
        }
        if (confirmed && s[k].snapshot && !(r.slip_snapshots_m == r.slip_snapshots_m)) r.slip_snapshots_m = s[k].slip_m;
        if (persists(split, k, c.persist) && !(r.split_slip_m == r.split_slip_m)) r.split_slip_m = s[k].slip_m;
        if (persists(step, k, c.persist) && !(r.untorn_step_slip_m == r.untorn_step_slip_m))
            r.untorn_step_slip_m = s[k].slip_m;
        if (persists(torn_top, k, c.persist) && !(r.torn_top_slip_m == r.torn_top_slip_m))
            r.torn_top_slip_m = s[k].slip_m;
    }
    return r;
}

}  // namespace stratadem
