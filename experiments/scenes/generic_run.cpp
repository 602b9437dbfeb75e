//! \file generic_run.cpp  The stages of a generic scene (see generic_run.hpp).
#include "experiments/scenes/generic_run.hpp"

#include "core/io/provenance.hpp"
#include "experiments/runtime/engine_progress.hpp"
#include "experiments/runtime/interrupt.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/runtime/thermo_log.hpp"
#include "experiments/scenes/run_checkpoint.hpp"
#include "kernels/diagnostics.hpp"

#include <cmath>
#include <cstdio>

namespace stratadem {

namespace {

//! Drives the stages of a generic scene and writes its snapshots.
class SceneRunner {
public:
    SceneRunner(Scene& scene, RunDirectory& dir, Provenance prov, bool quiet, bool resumed)
        : scene_(scene), dir_(dir), prov_(std::move(prov)), progress_(quiet ? 0.0 : scene.spec.output.progress_every),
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
            const int n = finish_generic_settle(scene_);
            if (n >= 0) {
                note("bonded after settling: " + std::to_string(n) + " bonds");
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
        if (c.str("run.kind") != "scene")
            throw std::runtime_error("checkpoint '" + c.source + "' is not of a generic scene");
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
    //! Also when a SIGINT or SIGTERM asked the run to stop: then it ends here, after the checkpoint.
    void maybe_checkpoint()
    {
        const double t = scene_.engine->time();
        const int signal = interrupt_signal();
        if (!signal && !clock_.due(t)) return;
        clock_.written(t);
        Checkpoint c;
        save_schedule(c);
        const std::string file = write_run_checkpoint(scene_, dir_, prov_, c);
        if (signal) stop_interrupted(scene_, dir_, signal, "t = " + num(t) + " s", file);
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
        const auto model_state = [&e] { return progress_state(e); };
        // the whole run in model seconds from t = 0: the settle (to its bound until it has ended), then the run
        const double run_total = (phase_ == 0 ? scene_.spec.stages.settle_time : t0) + scene_.spec.stages.run_time;
        progress_.start_stage(name);
        bool ended_early = false;
        while (done < nsteps) {
            const long n = std::min(chunk, nsteps - done);
            e.run(n);
            done += n;
            thermo_.maybe_write(e, name.c_str());
            progress_.set_run_progress(e.time(), run_total);
            progress_.update(name, e.time() - t0, duration, "s", e.step_count(), model_state);
            if (every > 0 && e.time() >= next_snapshot_ - 1e-12) {
                snapshot(name);
                while (next_snapshot_ <= e.time() + 1e-12) next_snapshot_ += every;
            }
            if (stop_speed > 0 && fastest_particle(e.state()).speed < stop_speed) {
                note(name + ": ended early, quasi-static (all speeds < " + num(stop_speed) + " m/s) after " +
                     num(e.time() - t0) + " s of its " + num(duration) + " s");
                ended_early = true;
                break;
            }
            if (done < nsteps) maybe_checkpoint();
        }
        if (stop_speed > 0 && !ended_early)
            note(name + ": ran to its bound of " + num(duration) +
                 " s, not quasi-static: " + std::to_string(count_faster(e.state(), stop_speed)) + " of " +
                 std::to_string(count_free(e.state())) + " free particles still faster than " + num(stop_speed) +
                 " m/s (max " + num(fastest_particle(e.state()).speed) + " m/s)");
        progress_.update(name, e.time() - t0, duration, "s", e.step_count(), model_state, true);
    }

    Scene& scene_;
    RunDirectory& dir_;
    Provenance prov_;
    Progress progress_;
    long last_snapshot_step_ = -1;
    double next_snapshot_ = 0;
    // the schedule (saved in checkpoints)
    int phase_ = 0;        //!< 0 settle stage (or before it), 1 run stage
    long stage_done_ = 0;  //!< steps of the current stage done
    double stage_t0_ = 0;  //!< model time the stage began, s
    CheckpointClock clock_;
    ThermoLog thermo_;
};

}  // namespace

void run_generic_scene(Scene& scene, RunDirectory& dir, const Provenance& prov, bool quiet, const Checkpoint* resume)
{
    SceneRunner(scene, dir, prov, quiet, resume != nullptr).run(resume);
}

}  // namespace stratadem
