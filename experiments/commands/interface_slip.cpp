//! \file interface_slip.cpp  `stratadem interface-slip` (interface_slip.hpp).
#include "experiments/commands/interface_slip.hpp"

#include "experiments/runtime/python_script.hpp"
#include "repro/interface_slip_run.hpp"
#include "repro/run_files.hpp"

#include <cstdio>
#include <filesystem>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

ExitStatus fail(ExitStatus s, const std::string& message)
{
    std::fprintf(stderr, "stratadem interface-slip: error: %s\n", message.c_str());
    return s;
}

}  // namespace

ExitStatus interface_slip_command(const InterfaceSlipCommandOptions& o)
{
    if (!(o.bin_width_m > 0 && o.bin_width_m <= 1000))
        return fail(ExitStatus::bad_input, "--bin must be in (0, 1000] m");
    if (!(o.threshold_m >= 0)) return fail(ExitStatus::bad_input, "--threshold must be >= 0 m");
    InterfaceSlipRunRequest r;
    r.run_dir = o.run_dir;
    r.out_dir = o.out;
    r.options.bin_width = o.bin_width_m;
    r.zone_threshold_m = o.threshold_m;
    if (!o.quiet)
        r.progress = [](double slip, int entries) {
            if (entries % 10 == 0) {
                std::fprintf(stderr, "[interface-slip] %d entries, slip %.0f m\n", entries, slip);
                std::fflush(stderr);
            }
        };
    InterfaceSlipRunResult result;
    try {
        result = interface_slip_run(r);
    } catch (const AnalysisInputError& e) {
        return fail(ExitStatus::bad_input, e.what());
    } catch (const std::invalid_argument& e) {
        return fail(ExitStatus::bad_input, e.what());
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    std::printf("%s\n", result.path.c_str());
    if (!o.quiet)
        std::fprintf(stderr, "[interface-slip] %d entries, %d snapshots, %d interfaces\n", result.entries,
                     result.snapshots, result.interfaces);
    const fs::path out = fs::path(result.path).parent_path();
    std::vector<std::string> args{result.path, (out / "figures" / "interface_slip.png").string()};
    const fs::path trishear = fs::path(o.run_dir) / "trishear.json";
    if (fs::exists(trishear)) args.insert(args.end(), {"--trishear", trishear.string()});
    run_python_script("stratadem interface-slip", "plot_interface_slip.py", args,
                      (out / "interface_slip.log").string());
    return ExitStatus::done;
}

}  // namespace stratadem
