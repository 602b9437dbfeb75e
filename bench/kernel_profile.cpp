//! \file kernel_profile.cpp  Kernel-by-kernel timing through the Kokkos Tools callbacks.
#include "bench/kernel_profile.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

namespace stratadem::bench {
namespace {

using Clock = std::chrono::steady_clock;
struct Total {
    double seconds = 0;
    long calls = 0;
};
std::map<std::string, Total> kernels, regions;
std::vector<std::pair<std::string, Clock::time_point>> open_kernels, open_regions;

void begin_kernel(const char* name, std::uint32_t, std::uint64_t* id)
{
    *id = open_kernels.size();
    open_kernels.emplace_back(name, Clock::now());
}
void end_kernel(std::uint64_t)
{
    const auto t = Clock::now();
    auto& k = kernels[open_kernels.back().first];
    k.seconds += std::chrono::duration<double>(t - open_kernels.back().second).count();
    ++k.calls;
    open_kernels.pop_back();
}
void push_region(const char* name)
{
    open_regions.emplace_back(name, Clock::now());
}
void pop_region()
{
    const auto t = Clock::now();
    auto& r = regions[open_regions.back().first];
    r.seconds += std::chrono::duration<double>(t - open_regions.back().second).count();
    ++r.calls;
    open_regions.pop_back();
}

void set_callbacks(bool on)
{
    namespace kt = Kokkos::Tools::Experimental;
    kt::set_begin_parallel_for_callback(on ? begin_kernel : nullptr);
    kt::set_begin_parallel_reduce_callback(on ? begin_kernel : nullptr);
    kt::set_begin_parallel_scan_callback(on ? begin_kernel : nullptr);
    kt::set_end_parallel_for_callback(on ? end_kernel : nullptr);
    kt::set_end_parallel_reduce_callback(on ? end_kernel : nullptr);
    kt::set_end_parallel_scan_callback(on ? end_kernel : nullptr);
    kt::set_push_region_callback(on ? push_region : nullptr);
    kt::set_pop_region_callback(on ? pop_region : nullptr);
}

}  // namespace

void profile_steps(Engine& engine, const std::string& label, long elements, long steps)
{
    kernels.clear();
    regions.clear();
    const int rebuilds0 = engine.rebuild_count();
    set_callbacks(true);
    Kokkos::fence();
    const auto t0 = Clock::now();
    engine.run(steps);
    Kokkos::fence();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    set_callbacks(false);
    const double per = 1e9 / (static_cast<double>(elements) * static_cast<double>(steps));
    std::vector<std::pair<std::string, Total>> rows(kernels.begin(), kernels.end());
    std::sort(rows.begin(), rows.end(),
              [](const auto& a, const auto& b) { return a.second.seconds > b.second.seconds; });
    double in_kernels = 0;
    for (const auto& r : rows) in_kernels += r.second.seconds;
    std::printf("\nprofile %s: %ld steps, %d rebuilds, %.2f ns per element-step (wall, timers on)\n", label.c_str(),
                steps, engine.rebuild_count() - rebuilds0, wall * per);
    std::printf("  %-44s %8s %12s %7s\n", "kernel", "calls", "ns/(N step)", "share");
    for (const auto& r : rows)
        std::printf("  %-44s %8ld %12.3f %6.1f%%\n", r.first.c_str(), r.second.calls, r.second.seconds * per,
                    100.0 * r.second.seconds / wall);
    std::printf("  %-44s %8s %12.3f %6.1f%%\n", "(host code between kernels)", "", (wall - in_kernels) * per,
                100.0 * (wall - in_kernels) / wall);
    for (const auto& r : regions)
        std::printf("  region %-37s %8ld %12.3f %6.1f%%  (its kernels included above)\n", r.first.c_str(),
                    r.second.calls, r.second.seconds * per, 100.0 * r.second.seconds / wall);
    std::fflush(stdout);
}

}  // namespace stratadem::bench
