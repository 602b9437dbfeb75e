//! \file scene_run.cpp  One run of a scene (see scene_run.hpp).
#include "experiments/scenes/scene_run.hpp"

#include "core/spec/config_error.hpp"
#include "core/io/provenance.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/scenes/fault_fold.hpp"
#include "experiments/scenes/generic_run.hpp"
#include "experiments/runtime/interrupt.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/thermo_log.hpp"
#include "experiments/scenes/run_checkpoint.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "kernels/diagnostics.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stratadem {
namespace {

//! Runs the scene in `dir` (from the start, or from `resume`) and turns what stops it into the exit
//! status. A fresh run refused by a later time-step check with nothing finished leaves no directory.
ExitStatus execute(Scene& scene, std::unique_ptr<RunDirectory>& dir, const Provenance& prov, bool quiet,
                   const Checkpoint* resume)
{
    const std::string out = dir->path();
    try {
        if (scene.spec.fault_fold.enabled)
            run_fault_fold(scene, *dir, prov, quiet, resume);
        else
            run_generic_scene(scene, *dir, prov, quiet, resume);
    } catch (const RunInterrupted& err) {
        std::fprintf(stderr, "stratadem run: %s\n", err.what());
        return err.signal() == SIGTERM ? ExitStatus::terminated : ExitStatus::interrupted;
    } catch (const GuardError& err) {
        dir->log(std::string("stopped: ") + err.what());
        std::fprintf(stderr, "stratadem run: stopped: %s\n(snapshots written so far are kept in %s)\n", err.what(),
                     out.c_str());
        return ExitStatus::guard;
    } catch (const ConfigError& err) {
        // refused at a later time-step check (after settling or bonding)
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        if (!resume && dir->snapshot_files().empty()) {
            dir.reset();
            std::error_code ec;
            std::filesystem::remove_all(out, ec);  // nothing finished in it: leave no run directory
        } else {
            dir->log(std::string("stopped: ") + err.what());
        }
        return ExitStatus::bad_input;
    } catch (const std::exception& err) {
        dir->log(std::string("failed: ") + err.what());
        std::fprintf(stderr, "stratadem run: failed: %s\n(snapshots written so far are kept in %s)\n", err.what(),
                     out.c_str());
        return ExitStatus::failed;
    }
    if (!quiet) std::fprintf(stderr, "run directory: %s\n", out.c_str());
    return ExitStatus::done;
}

//! The last non-blank line of a text file ("" if none or unreadable).
std::string last_line(const std::string& file)
{
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string t = text.str();
    const std::size_t end = t.find_last_not_of(" \t\r\n");
    if (end == std::string::npos) return "";
    const std::size_t newline = t.rfind('\n', end);
    const std::size_t from = newline == std::string::npos ? 0 : newline + 1;
    return t.substr(from, end + 1 - from);
}

ExitStatus resume_error(ExitStatus status, const std::string& what)
{
    std::fprintf(stderr, "stratadem run --resume: %s\n", what.c_str());
    return status;
}

//! `stratadem run --resume RUN_DIR`: continues from the newest good checkpoint, with the run's own
//! recorded configuration (config.resolved.toml).
ExitStatus resume_run(const SceneRunRequest& o)
{
    namespace fs = std::filesystem;
    const std::string& path = o.resume;
    if (!o.scene_file.empty() || !o.overrides.empty() || o.seed || !o.out.empty())
        return resume_error(ExitStatus::bad_input,
                            "error: --resume RUN_DIR takes no scene file, --set, --seed or --out (the run continues "
                            "with its own recorded configuration, " +
                                path + "/config.resolved.toml)");
    std::error_code ec;
    const fs::path config = fs::path(path) / "config.resolved.toml";
    if (!fs::is_directory(path, ec))
        return resume_error(ExitStatus::bad_input, "error: run directory '" + path + "' does not exist");
    if (!fs::is_regular_file(config, ec))
        return resume_error(ExitStatus::bad_input,
                            "error: '" + path + "' is not a run directory (no config.resolved.toml)");
    const std::string last = last_line((fs::path(path) / "log.txt").string());
    if (last.rfind("done:", 0) == 0) {
        if (!o.quiet)
            std::fprintf(stderr, "stratadem run --resume: '%s' is finished (%s): nothing to resume\n", path.c_str(),
                         last.c_str());
        return ExitStatus::done;
    }
    if (last.rfind("stopped: stability guard", 0) == 0)
        return resume_error(ExitStatus::guard,
                            "'" + path + "' was stopped by the stability guard; resuming would stop it again (" + last +
                                ")");
    if (last.rfind("stopped:", 0) == 0)
        return resume_error(ExitStatus::bad_input, "error: '" + path +
                                                       "' was stopped by bad input; resuming would stop it again (" +
                                                       last + ")");

    Scene scene;
    std::string recorded;
    try {
        std::ifstream in(config, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        recorded = text.str();
        const SceneSpec spec = read_scene(config.string(), {}, std::nullopt);
        scene = spec.fault_fold.enabled ? build_fault_fold(spec) : build_scene(spec);
        scene.spec.resolved_toml = recorded;  // provenance: the run's configuration as first written
    } catch (const std::exception& err) {
        return resume_error(ExitStatus::bad_input, std::string("error: ") + err.what());
    }
    std::unique_ptr<RunDirectory> dir;
    LoadedCheckpoint ckpt;
    try {
        dir = std::make_unique<RunDirectory>(path, RunDirectory::Reopen{});
        dir->set_slip_as_time(scene.spec.fault_fold.enabled);
        std::vector<std::string> rejected;
        try {
            ckpt = load_newest_checkpoint(path, recorded, rejected);
        } catch (...) {
            for (const auto& r : rejected) std::fprintf(stderr, "stratadem run --resume: refused %s\n", r.c_str());
            throw;
        }
        for (const auto& r : rejected) {
            std::fprintf(stderr, "stratadem run --resume: refused %s; using the one before\n", r.c_str());
            dir->log("resume: refused " + r);
        }
        restore_run(scene, *dir, ckpt.data);
    } catch (const std::exception& err) {
        return resume_error(ExitStatus::bad_input, std::string("error: ") + err.what());
    }
    if (o.quiet) scene.spec.output.progress_every = 0;
    const Provenance prov = make_provenance(scene.spec.seed, scene.spec.name, recorded, o.command_line);
    if (prov.git_revision != ckpt.prov.git_revision)
        dir->log("resume: warning: the checkpoint was written by revision " + ckpt.prov.git_revision + ", this is " +
                 prov.git_revision + " (bit-identical continuation needs the same build)");
    const std::string line = "resumed from " + ckpt.path + " at step " + std::to_string(scene.engine->step_count()) +
                             " (t = " + std::to_string(scene.engine->time()) + " s)";
    dir->log(line);
    dir->log(provenance_text(prov));
    if (!o.quiet) std::fprintf(stderr, "%s\n", line.c_str());
    return execute(scene, dir, prov, o.quiet, &ckpt.data);
}

}  // namespace

ExitStatus run_scene(const SceneRunRequest& o)
{
    if (!o.resume.empty()) return resume_run(o);
    Scene scene;
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.seed);
        scene = spec.fault_fold.enabled ? build_fault_fold(spec) : build_scene(spec);
    } catch (const std::exception& err) {  // ConfigError, or a scene that cannot be built
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        return ExitStatus::bad_input;
    }
    const std::string out =
        o.out.empty() ? "runs/" + scene.spec.name + "-seed" + std::to_string(scene.spec.seed) : o.out;
    std::unique_ptr<RunDirectory> dir;
    try {
        dir = std::make_unique<RunDirectory>(out, scene.spec.resolved_toml);
        dir->set_slip_as_time(scene.spec.fault_fold.enabled);
    } catch (const std::exception& err) {
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        return ExitStatus::bad_input;
    }
    if (o.quiet) scene.spec.output.progress_every = 0;
    const Provenance prov = make_provenance(scene.spec.seed, scene.spec.name, scene.spec.resolved_toml, o.command_line);
    dir->log(provenance_text(prov));
    return execute(scene, dir, prov, o.quiet, nullptr);
}

}  // namespace stratadem
