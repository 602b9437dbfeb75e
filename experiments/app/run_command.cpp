#include "experiments/app/run_command.hpp"

#include "core/config_error.hpp"
#include "core/provenance.hpp"
#include "core/scene_reader.hpp"
#include "experiments/app/fault_fold.hpp"
#include "experiments/app/progress.hpp"
#include "experiments/app/thermo_log.hpp"
#include "experiments/app/run_checkpoint.hpp"
#include "experiments/app/run_directory.hpp"
#include "experiments/app/scene_builder.hpp"
#include "kernels/diagnostics.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stratadem {
namespace {

//! Drives the stages of a generic scene and writes its snapshots.
class SceneRunner {
public:
    SceneRunner(Scene& scene, RunDirectory& dir, Provenance prov, bool quiet, bool resumed)
        : scene_(scene), dir_(dir), prov_(std::move(prov)),
          progress_(quiet ? 0.0 : scene.spec.output.progress_every),
          clock_(scene.spec.output.checkpoint_every_time, scene.spec.output.checkpoint_every_wall),
          thermo_(dir.path(), scene.spec.output.thermo_every, false, resumed ? scene.engine->step_count() : -1)
    {
    }

    //! From the start, or (resume) from a checkpoint whose engine state is already restored.
    void run(const Checkpoint* resume)
    {
        const StagesSpec& st = scene_.spec.stages;
        Engine& e = *scene_.engine;
        if (resume) {
            restore_schedule(*resume);
        } else {
            note("particles: " + std::to_string(e.state().n) + ", bonds: " + std::to_string(e.bonds().count) +
                 ", dt = " + num(scene_.dt) + " s (critical " + num(scene_.critical.dt) + " s, " +
                 (scene_.critical.estimate == StepEstimate::local
                      ? describe(scene_.critical)
                      : "coordination " + std::to_string(scene_.critical.coordination)) +
                 ")");
            snapshot("initial");
            stage_t0_ = e.time();
            if (st.settle_time > 0) e.set_bodies_moving(false);
        }
        if (phase_ == 0 && st.settle_time > 0) {
            stage("settle", st.settle_time, st.settle_max_speed);
            const PackSpec& pack = scene_.spec.particles.pack;
            if (scene_.spec.particles.source == ParticleSource::pack && pack.layer_thickness > 0)
                assign_layers_by_height(e, pack.y0, pack.layer_thickness);
            if (st.bond_at == "after_settle") {
                const int n = e.create_bonds(st.bond_tolerance);
                note("bonded after settling: " + std::to_string(n) + " bonds");
                choose_time_step(scene_, "after_settle");
                note("dt = " + num(scene_.dt) + " s (critical " + num(scene_.critical.dt) + " s)");
            }
            snapshot("settled");
        }
        if (phase_ == 0) {
            phase_ = 1;
            stage_done_ = 0;
            stage_t0_ = e.time();
            if (st.run_time > 0) e.set_bodies_moving(true);
        }
        if (st.run_time > 0) stage("run", st.run_time, 0.0);
        snapshot("final");
        note("done: " + std::to_string(e.step_count()) + " steps, " + std::to_string(count_broken(e.bonds())) +
             " broken bonds, wall time " + Progress::clock(progress_.elapsed()));
    }

private:
    static std::string num(double v)
    {
        std::ostringstream os;
        os.precision(6);
        os << v;
        return os.str();
    }

    void note(const std::string& line)
    {
        dir_.log(line);
        if (progress_enabled()) std::fprintf(stderr, "%s\n", line.c_str());
    }
    bool progress_enabled() const { return scene_.spec.output.progress_every > 0; }

    void snapshot(const std::string& label)
    {
        Engine& e = *scene_.engine;
        if (last_snapshot_step_ == e.step_count() && !dir_.snapshot_files().empty()) return;
        const std::string file = dir_.write_snapshot(frame_of(scene_, label), prov_);
        last_snapshot_step_ = e.step_count();
        dir_.log("snapshot " + file + " (" + label + ", t = " + num(e.time()) + " s, step " +
                 std::to_string(e.step_count()) + ")");
    }

    // ---- checkpoints: the schedule ("run.*") beside the engine state ----------------------------

    void save_schedule(Checkpoint& c) const
    {
        c.put("run.kind", "scene");
        c.put("run.phase", phase_);
        c.put("run.stage_done", static_cast<std::int64_t>(stage_done_));
        c.put("run.stage_t0", stage_t0_);
        c.put("run.last_snapshot_step", static_cast<std::int64_t>(last_snapshot_step_));
        c.f64["run.next"] = {next_snapshot_, clock_.next()};
    }

    void restore_schedule(const Checkpoint& c)
    {
        if (c.str("run.kind") != "scene") throw std::runtime_error("checkpoint '" + c.source + "' is not of a generic scene");
        phase_ = c.int32("run.phase");
        stage_done_ = static_cast<long>(c.int64("run.stage_done"));
        stage_t0_ = c.real("run.stage_t0");
        last_snapshot_step_ = static_cast<long>(c.int64("run.last_snapshot_step"));
        const auto& next = c.f64s("run.next");
        if (next.size() != 2) throw std::runtime_error("checkpoint '" + c.source + "': bad run.next");
        next_snapshot_ = next[0];
        clock_.set_next(next[1]);
    }

    //! Writes a checkpoint when one is due (between chunks of steps, after the events).
    void maybe_checkpoint()
    {
        const double t = scene_.engine->time();
        if (!clock_.due(t)) return;
        clock_.written(t);
        Checkpoint c;
        save_schedule(c);
        write_run_checkpoint(scene_, dir_, prov_, c);
    }

    //! Runs `duration` seconds of model time (or until every particle is slower than stop_speed),
    //! from the stage's progress (stage_done_ steps since stage_t0_).
    void stage(const std::string& name, double duration, double stop_speed)
    {
        Engine& e = *scene_.engine;
        const double every = scene_.spec.output.snapshot_every;
        const double t0 = stage_t0_;
        const long nsteps = static_cast<long>(std::ceil(duration / scene_.dt - 1e-9));
        const long chunk = 100;
        long& done = stage_done_;
        while (done < nsteps) {
            const long n = std::min(chunk, nsteps - done);
            e.run(n);
            done += n;
            thermo_.maybe_write(e, name.c_str());
            progress_.update(name, e.time() - t0, duration, "s", e.step_count());
            if (every > 0 && e.time() >= next_snapshot_ - 1e-12) {
                snapshot(name);
                while (next_snapshot_ <= e.time() + 1e-12) next_snapshot_ += every;
            }
            if (stop_speed > 0 && fastest_particle(e.state()).speed < stop_speed) {
                note(name + ": quasi-static (all speeds < " + num(stop_speed) + " m/s) after " + num(e.time() - t0) +
                     " s");
                break;
            }
            if (done < nsteps) maybe_checkpoint();
        }
        progress_.update(name, e.time() - t0, duration, "s", e.step_count(), true);
    }

    Scene& scene_;
    RunDirectory& dir_;
    Provenance prov_;
    Progress progress_;
    long last_snapshot_step_ = -1;
    double next_snapshot_ = 0;
    // the schedule (saved in checkpoints)
    int phase_ = 0;          //!< 0 settle stage (or before it), 1 run stage
    long stage_done_ = 0;    //!< steps of the current stage done
    double stage_t0_ = 0;    //!< model time the stage began, s
    CheckpointClock clock_;
    ThermoLog thermo_;
};

} // namespace

namespace {

//! Runs the scene in `dir` (from the start, or from `resume`) and turns what stops it into the exit
//! status. A fresh run refused by a later time-step check with nothing finished leaves no directory.
int execute(Scene& scene, std::unique_ptr<RunDirectory>& dir, const Provenance& prov, bool quiet,
            const Checkpoint* resume)
{
    const std::string out = dir->path();
    try {
        if (scene.spec.fault_fold.enabled)
            run_fault_fold(scene, *dir, prov, quiet, resume);
        else
            SceneRunner(scene, *dir, prov, quiet, resume != nullptr).run(resume);
    } catch (const GuardError& err) {
        dir->log(std::string("stopped: ") + err.what());
        std::fprintf(stderr, "stratadem run: stopped: %s\n(snapshots written so far are kept in %s)\n", err.what(),
                     out.c_str());
        return 3;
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
        return 2;
    } catch (const std::exception& err) {
        dir->log(std::string("failed: ") + err.what());
        std::fprintf(stderr, "stratadem run: failed: %s\n(snapshots written so far are kept in %s)\n", err.what(),
                     out.c_str());
        return 1;
    }
    if (!quiet) std::fprintf(stderr, "run directory: %s\n", out.c_str());
    return 0;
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

int resume_error(int status, const std::string& what)
{
    std::fprintf(stderr, "stratadem run --resume: %s\n", what.c_str());
    return status;
}

//! `stratadem run --resume RUN_DIR`: continues from the newest good checkpoint, with the run's own
//! recorded configuration (config.resolved.toml).
int resume_run(const RunOptions& o)
{
    namespace fs = std::filesystem;
    const std::string& path = o.resume;
    if (!o.scene_file.empty() || !o.overrides.empty() || o.seed || !o.out.empty())
        return resume_error(2, "error: --resume RUN_DIR takes no scene file, --set, --seed or --out (the run "
                               "continues with its own recorded configuration, " + path + "/config.resolved.toml)");
    std::error_code ec;
    const fs::path config = fs::path(path) / "config.resolved.toml";
    if (!fs::is_directory(path, ec)) return resume_error(2, "error: run directory '" + path + "' does not exist");
    if (!fs::is_regular_file(config, ec))
        return resume_error(2, "error: '" + path + "' is not a run directory (no config.resolved.toml)");
    const std::string last = last_line((fs::path(path) / "log.txt").string());
    if (last.rfind("done:", 0) == 0) {
        if (!o.quiet) std::fprintf(stderr, "stratadem run --resume: '%s' is finished (%s): nothing to resume\n",
                                   path.c_str(), last.c_str());
        return 0;
    }
    if (last.rfind("stopped: stability guard", 0) == 0)
        return resume_error(3, "'" + path + "' was stopped by the stability guard; resuming would stop it again (" +
                                   last + ")");
    if (last.rfind("stopped:", 0) == 0)
        return resume_error(2, "error: '" + path + "' was stopped by bad input; resuming would stop it again (" + last +
                                   ")");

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
        return resume_error(2, std::string("error: ") + err.what());
    }
    std::unique_ptr<RunDirectory> dir;
    LoadedCheckpoint ckpt;
    try {
        dir = std::make_unique<RunDirectory>(path, RunDirectory::Reopen{});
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
        return resume_error(2, std::string("error: ") + err.what());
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

} // namespace

int run_scene_command(const RunOptions& o)
{
    if (!o.resume.empty()) return resume_run(o);
    Scene scene;
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.seed);
        scene = spec.fault_fold.enabled ? build_fault_fold(spec) : build_scene(spec);
    } catch (const std::exception& err) {  // ConfigError, or a scene that cannot be built
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        return 2;
    }
    const std::string out =
        o.out.empty() ? "runs/" + scene.spec.name + "-seed" + std::to_string(scene.spec.seed) : o.out;
    std::unique_ptr<RunDirectory> dir;
    try {
        dir = std::make_unique<RunDirectory>(out, scene.spec.resolved_toml);
    } catch (const std::exception& err) {
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        return 2;
    }
    if (o.quiet) scene.spec.output.progress_every = 0;
    const Provenance prov = make_provenance(scene.spec.seed, scene.spec.name, scene.spec.resolved_toml, o.command_line);
    dir->log(provenance_text(prov));
    return execute(scene, dir, prov, o.quiet, nullptr);
}

} // namespace stratadem
