//! \file study_error_time.cpp  `stratadem study error-vs-time`: the options checked, then the study run
//! (see study_error_time.hpp).
#include "experiments/commands/study_error_time.hpp"

#include <cmath>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

//! What is wrong with the options, the first thing found; "" when nothing is.
std::string option_error(const StudyErrorTimeOptions& o)
{
    if (o.seeds < 1) return "--seeds must be at least 1 (got " + std::to_string(o.seeds) + ")";
    if (o.jobs < 1) return "-j must be at least 1 (got " + std::to_string(o.jobs) + ")";
    if (!(o.tolerance >= 0) || !std::isfinite(o.tolerance))
        return "--tolerance must be a number >= 0 (a fraction of |reference mean|; got " + printf_g(o.tolerance) + ")";
    if (!(o.noise_factor > 0) || !std::isfinite(o.noise_factor))
        return "--noise-factor must be a number > 0 (got " + printf_g(o.noise_factor) + ")";
    std::error_code ec;
    if (o.scene_file.empty() || !fs::is_regular_file(o.scene_file, ec))
        return "scene file '" + o.scene_file + "' not found";
    for (const std::string& s : o.overrides)
        if (const char* k = level_key_of(s))
            return "--set " + s + ": " + k + " is set by each level (--levels RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]])";
    return "";
}

}  // namespace

ExitStatus study_error_time_command(const StudyErrorTimeOptions& o)
{
    if (const std::string bad = option_error(o); !bad.empty())
        return error_time_study_error(ExitStatus::bad_input, bad);
    return run_error_time_study(o);
}

}  // namespace stratadem
