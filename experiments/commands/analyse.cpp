//! \file analyse.cpp  `stratadem analyse`: the options checked, the run analysed (repro/run_analysis.hpp),
//! metrics.json written (see analyse.hpp).
#include "experiments/commands/analyse.hpp"

#include "repro/metrics_file.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

//! Prints "stratadem analyse: error: MESSAGE" on stderr; returns `status`.
ExitStatus fail(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem analyse: error: %s\n", message.c_str());
    return status;
}

//! What is wrong with the options, the first thing found; "" when nothing is.
std::string option_error(const AnalyseOptions& o)
{
    std::error_code ec;
    if (!fs::is_directory(o.run_dir, ec)) return "run directory '" + o.run_dir + "' does not exist";
    if (!(o.threshold_deg > 0 && o.threshold_deg < 90)) return "--threshold must be between 0 and 90 degrees";
    if (o.breach_persist < 0 || o.breach_persist > 1000)
        return "--breach-persist must be between 0 and 1000 entries (got " + std::to_string(o.breach_persist) + ")";
    if (!std::isfinite(o.breach_min_offset_m))
        return "--breach-min-offset must be a number of m (< 0: half the layer thickness)";
    if (!(o.breach_torn_depth_m >= 0 && o.breach_torn_depth_m < 1e5))
        return "--breach-torn-depth must be between 0 and 1e5 m (got " + std::to_string(o.breach_torn_depth_m) + ")";
    return "";
}

//! Prints the path of a file just written on stdout, at once.
void print_written(const std::string& path)
{
    std::printf("%s\n", path.c_str());
    std::fflush(stdout);
}

}  // namespace

ExitStatus analyse_run_directory(const AnalyseOptions& options)
{
    if (const std::string bad = option_error(options); !bad.empty()) return fail(ExitStatus::bad_input, bad);
    RunMetrics metrics;
    try {
        metrics = analyse_run(options, print_written);
    } catch (const AnalysisInputError& err) {
        return fail(ExitStatus::bad_input, err.what());
    } catch (const AnalysisOutputError& err) {
        return fail(ExitStatus::failed, err.what());
    }
    const std::string path = (fs::path(options.run_dir) / metrics_file_name).string();
    try {
        write_metrics_file(path, metrics);
    } catch (const std::exception& err) {
        return fail(ExitStatus::failed, err.what());
    }
    std::printf("%s\n", path.c_str());
    return ExitStatus::done;
}

}  // namespace stratadem
