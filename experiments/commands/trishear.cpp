//! \file trishear.cpp  `stratadem trishear` (trishear.hpp).
#include "experiments/commands/trishear.hpp"

#include "experiments/runtime/python_script.hpp"
#include "repro/trishear_fit.hpp"

#include <cstdio>
#include <filesystem>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

ExitStatus fail(ExitStatus s, const std::string& message)
{
    std::fprintf(stderr, "stratadem trishear: error: %s\n", message.c_str());
    return s;
}

}  // namespace

ExitStatus trishear_command(const TrishearOptions& o)
{
    // the options in the words of the command line; the run itself is checked by fit_run_trishear
    for (const double s : o.at_slip_m)
        if (!(s > 0)) return fail(ExitStatus::bad_input, "--at: every slip must be a number of m > 0");
    if (o.at_slip_m.empty()) return fail(ExitStatus::bad_input, "--at: at least one slip (m)");
    if (!(o.step_m > 0 && o.step_m <= 100)) return fail(ExitStatus::bad_input, "--step must be in (0, 100] m of slip");

    TrishearRunRequest r;
    r.run_dir = o.run_dir;
    r.out_dir = o.out;
    r.at_slip_m = o.at_slip_m;
    r.settings.fix_dip = o.fix_dip;
    r.settings.step_m = o.step_m;
    r.note = [](const std::string& line) { std::fprintf(stderr, "stratadem trishear: note: %s\n", line.c_str()); };
    if (!o.quiet)
        r.fitted = [](const TrishearFit& fit, double seconds) {
            const TrishearParams& b = fit.result.best;
            std::fprintf(stderr,
                         "[trishear] slip %.0f m (target %.0f m): P/S %.2f (%.2f-%.2f), apical %.1f deg (%.1f-%.1f), "
                         "dip %.1f deg, slip %.0f m, RMS misfit %.2f m, %zu horizons, %zu evaluations, %.0f s\n",
                         fit.slip_m, fit.target_slip_m, b.ps, fit.result.ps.min, fit.result.ps.max, b.apical_deg,
                         fit.result.apical_deg.min, fit.result.apical_deg.max, b.dip_deg, b.slip, fit.result.misfit,
                         fit.dem.size(), fit.result.evaluations, seconds);
            std::fflush(stderr);
        };
    TrishearRunResult result;
    try {
        result = fit_run_trishear(r);
    } catch (const TrishearInputError& e) {
        return fail(ExitStatus::bad_input, e.what());
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    std::printf("%s\n", result.path.c_str());
    const fs::path out = fs::path(result.path).parent_path();
    run_python_script("stratadem trishear", "plot_trishear.py", {result.path, (out / "figures").string()},
                      (out / "trishear.log").string());
    return ExitStatus::done;
}

}  // namespace stratadem
