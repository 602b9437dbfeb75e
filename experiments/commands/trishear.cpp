//! \file trishear.cpp  `stratadem trishear` (trishear.hpp).
#include "experiments/commands/trishear.hpp"

#include "core/atomic_file.hpp"
#include "experiments/runtime/python_script.hpp"
#include "repro/trishear_fit.hpp"

#include <chrono>
#include <cmath>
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
    std::error_code ec;
    if (!fs::is_directory(o.run_dir, ec)) return fail(ExitStatus::bad_input, "run directory '" + o.run_dir + "' does not exist");
    const fs::path metrics_path = fs::path(o.run_dir) / metrics_file_name;
    if (!fs::is_regular_file(metrics_path, ec))
        return fail(ExitStatus::bad_input, metrics_path.string() + " does not exist: run `stratadem analyse " +
                                               o.run_dir + "` first");
    for (const double s : o.at_slip_m)
        if (!(s > 0)) return fail(ExitStatus::bad_input, "--at: every slip must be a number of m > 0");
    if (o.at_slip_m.empty()) return fail(ExitStatus::bad_input, "--at: at least one slip (m)");
    if (!(o.step_m > 0 && o.step_m <= 100)) return fail(ExitStatus::bad_input, "--step must be in (0, 100] m of slip");

    RunMetrics metrics;
    try {
        metrics = read_metrics_file(metrics_path.string());
    } catch (const std::exception& e) {
        return fail(ExitStatus::bad_input, metrics_path.string() + ": " + e.what());
    }
    TrishearFitSettings settings;
    settings.fix_dip = o.fix_dip;
    settings.step_m = o.step_m;
    nlohmann::json doc;
    doc["format"] = "stratadem-trishear-1";
    doc["run_dir"] = fs::absolute(o.run_dir).lexically_normal().string();
    doc["fix_dip"] = o.fix_dip;
    doc["fits"] = nlohmann::json::array();
    for (const double target : o.at_slip_m) {
        const auto t0 = std::chrono::steady_clock::now();
        TrishearFit fit;
        try {
            fit = fit_trishear(metrics, target, settings);
        } catch (const std::invalid_argument& e) {
            return fail(ExitStatus::bad_input, metrics_path.string() + ": " + e.what());
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        doc["fits"].push_back(trishear_fit_json(fit));
        if (!o.quiet) {
            const TrishearParams& b = fit.result.best;
            std::fprintf(stderr,
                         "[trishear] slip %.0f m (target %.0f m): P/S %.2f (%.2f-%.2f), apical %.1f deg (%.1f-%.1f), "
                         "dip %.1f deg, slip %.0f m, RMS misfit %.2f m, %zu horizons, %zu evaluations, %.0f s\n",
                         fit.slip_m, target, b.ps, fit.result.ps.min, fit.result.ps.max, b.apical_deg,
                         fit.result.apical_deg.min, fit.result.apical_deg.max, b.dip_deg, b.slip, fit.result.misfit,
                         fit.dem.size(), fit.result.evaluations, seconds);
        }
    }
    const fs::path out = o.out.empty() ? fs::path(o.run_dir) : fs::path(o.out);
    fs::create_directories(out, ec);
    if (ec) return fail(ExitStatus::failed, "cannot create '" + out.string() + "': " + ec.message());
    const fs::path json_path = out / "trishear.json";
    try {
        write_file_atomically(json_path.string(), doc.dump(1) + "\n");
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    std::printf("%s\n", json_path.string().c_str());
    run_python_script("stratadem trishear", "plot_trishear.py", {json_path.string(), (out / "figures").string()},
                      (out / "trishear.log").string());
    return ExitStatus::done;
}

}  // namespace stratadem
