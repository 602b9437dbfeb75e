//! \file cover_faults.cpp  `stratadem cover-faults` (cover_faults.hpp).
#include "experiments/commands/cover_faults.hpp"

#include "experiments/runtime/python_script.hpp"
#include "repro/cover_faults_run.hpp"
#include "repro/run_files.hpp"

#include <cstdio>
#include <filesystem>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

ExitStatus fail(ExitStatus s, const std::string& message)
{
    std::fprintf(stderr, "stratadem cover-faults: error: %s\n", message.c_str());
    return s;
}

}  // namespace

ExitStatus cover_faults_command(const CoverFaultsCommandOptions& o)
{
    if (!(o.window_m > 0 && o.window_m <= 500)) return fail(ExitStatus::bad_input, "--window must be in (0, 500] m");
    if (!(o.min_height_m >= 0)) return fail(ExitStatus::bad_input, "--min-height must be >= 0 m");
    if (!(o.max_run_width_m > 0)) return fail(ExitStatus::bad_input, "--max-run-width must be > 0 m");
    CoverFaultsRunRequest r;
    r.run_dir = o.run_dir;
    r.out_dir = o.out;
    r.strata = o.growth ? FaultStrata::growth : FaultStrata::pregrowth;
    r.window_m = o.window_m;
    r.options.min_height = o.min_height_m;
    r.options.max_run_width = o.max_run_width_m;
    if (!o.quiet)
        r.progress = [](double slip, int entries) {
            if (entries % 10 == 0) {
                std::fprintf(stderr, "[cover-faults] %d entries, slip %.0f m\n", entries, slip);
                std::fflush(stderr);
            }
        };
    CoverFaultsRunResult result;
    try {
        result = cover_faults_run(r);
    } catch (const AnalysisInputError& e) {
        return fail(ExitStatus::bad_input, e.what());
    } catch (const std::invalid_argument& e) {
        return fail(ExitStatus::bad_input, e.what());
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    std::printf("%s\n", result.path.c_str());
    if (!o.quiet)
        std::fprintf(stderr, "[cover-faults] %d entries, %d snapshots measured\n", result.entries, result.measured);
    const fs::path file(result.path), out = file.parent_path(), stem = file.stem();
    run_python_script("stratadem cover-faults", "plot_cover_faults.py",
                      {result.path, (out / "figures" / stem).string() + ".png"}, (out / stem).string() + ".log");
    return ExitStatus::done;
}

}  // namespace stratadem
