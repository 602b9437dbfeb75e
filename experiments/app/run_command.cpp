#include "experiments/app/run_command.hpp"

#include "core/config_error.hpp"
#include "core/provenance.hpp"
#include "core/scene_reader.hpp"
#include "experiments/app/fault_fold.hpp"
#include "experiments/app/progress.hpp"
#include "experiments/app/run_directory.hpp"
#include "experiments/app/scene_builder.hpp"
#include "kernels/diagnostics.hpp"

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <sstream>

namespace stratadem {
namespace {

//! Drives the stages of a generic scene and writes its snapshots.
class SceneRunner {
public:
    SceneRunner(Scene& scene, RunDirectory& dir, Provenance prov, bool quiet)
        : scene_(scene), dir_(dir), prov_(std::move(prov)),
          progress_(quiet ? 0.0 : scene.spec.output.progress_every)
    {
    }

    void run()
    {
        const StagesSpec& st = scene_.spec.stages;
        Engine& e = *scene_.engine;
        note("particles: " + std::to_string(e.state().n) + ", bonds: " + std::to_string(e.bonds().count) +
             ", dt = " + num(scene_.dt) + " s (critical " + num(scene_.critical.dt) + " s, coordination " +
             std::to_string(scene_.critical.coordination) + ")");
        snapshot("initial");
        if (st.settle_time > 0) {
            e.set_bodies_moving(false);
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
        if (st.run_time > 0) {
            e.set_bodies_moving(true);
            stage("run", st.run_time, 0.0);
        }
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

    //! Runs `duration` seconds of model time (or until every particle is slower than stop_speed).
    void stage(const std::string& name, double duration, double stop_speed)
    {
        Engine& e = *scene_.engine;
        const double every = scene_.spec.output.snapshot_every;
        const double t0 = e.time();
        const long nsteps = static_cast<long>(std::ceil(duration / scene_.dt - 1e-9));
        const long chunk = 100;
        for (long done = 0; done < nsteps;) {
            const long n = std::min(chunk, nsteps - done);
            e.run(n);
            done += n;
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
        }
        progress_.update(name, e.time() - t0, duration, "s", e.step_count(), true);
    }

    Scene& scene_;
    RunDirectory& dir_;
    Provenance prov_;
    Progress progress_;
    long last_snapshot_step_ = -1;
    double next_snapshot_ = 0;
};

} // namespace

int run_scene_command(const RunOptions& o)
{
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
    try {
        if (scene.spec.fault_fold.enabled)
            run_fault_fold(scene, *dir, prov, o.quiet);
        else
            SceneRunner(scene, *dir, prov, o.quiet).run();
    } catch (const GuardError& err) {
        dir->log(std::string("stopped: ") + err.what());
        std::fprintf(stderr, "stratadem run: stopped: %s\n(snapshots written so far are kept in %s)\n", err.what(),
                     out.c_str());
        return 3;
    } catch (const ConfigError& err) {
        // refused at a later time-step check (after settling or bonding)
        std::fprintf(stderr, "stratadem run: error: %s\n", err.what());
        if (dir->snapshot_files().empty()) {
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
    if (!o.quiet) std::fprintf(stderr, "run directory: %s\n", out.c_str());
    return 0;
}

} // namespace stratadem
