#include "experiments/scenes/fault_fold.hpp"

#include "core/spec/config_error.hpp"
#include "core/geometry/deposition.hpp"
#include "core/geometry/packing.hpp"
#include "core/io/provenance.hpp"
#include "core/render/render.hpp"
#include "experiments/runtime/engine_progress.hpp"
#include "experiments/runtime/interrupt.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/thermo_log.hpp"
#include "experiments/scenes/run_checkpoint.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/runtime/stage_clock.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/particles.hpp"
#include "repro/bonded_blocks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace stratadem {
namespace {

constexpr double kPi = 3.14159265358979323846;

//! Discs along the segment a -> b, touching (spacing 2 r), centres on the segment.
void add_row(std::vector<Disc>& discs, double ax, double ay, double bx, double by, double r)
{
    const double len = std::hypot(bx - ax, by - ay);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (2 * r))));
    for (int k = 0; k <= n; ++k) discs.push_back({ax + (bx - ax) * k / n, ay + (by - ay) * k / n, r});
}

std::string num(double v)
{
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

}  // namespace

FaultFoldGeometry fault_fold_geometry(const SceneSpec& spec)
{
    const FaultFoldSpec& f = spec.fault_fold;
    FaultFoldGeometry g;
    const double s = f.scale();
    g.rmin = f.radius_min * s;
    g.rmax = f.radius_max * s;
    g.layer_thickness = f.layer_thickness * s;
    g.bond_tolerance = f.bond_tolerance * s;
    g.growth_interval = f.growth_interval * s;
    g.tip_x = f.tip_x;
    const double dip = f.dip * kPi / 180.0;
    // the hanging wall moves down the fault, away from the footwall
    g.slip_dx = (f.hanging_wall_right ? 1.0 : -1.0) * std::cos(dip);
    g.slip_dy = -std::sin(dip);
    g.basement_material = static_cast<int>(spec.materials.size());
    return g;
}

RenderOptions fault_fold_figure_options(const SceneSpec& spec, bool fault_trace, bool sea_level)
{
    const FaultFoldSpec& f = spec.fault_fold;
    const FaultFoldGeometry g = fault_fold_geometry(spec);
    RenderOptions o;
    o.scene = spec.name + " (" + to_string(f.resolution) + ")";
    o.sea_level = sea_level;
    if (fault_trace) {
        const double length = f.slip + 4 * g.rmax;  // the footwall's fault face (build_fault_fold)
        o.fault_x0 = g.tip_x, o.fault_y0 = 0.0;
        o.fault_x1 = g.tip_x + length * g.slip_dx, o.fault_y1 = length * g.slip_dy;
    }
    return o;
}

Scene build_fault_fold(const SceneSpec& spec)
{
    const auto t0 = std::chrono::steady_clock::now();
    const FaultFoldSpec& f = spec.fault_fold;
    const FaultFoldGeometry g = fault_fold_geometry(spec);
    Scene scene;
    scene.spec = spec;
    for (const auto& m : spec.materials) scene.material_names.push_back(m.name);
    scene.material_names.push_back("basement");

    // ---- basement: rows of kinematic discs, built for a right-hand hanging wall, mirrored if left
    const double rb = g.rmin, dip = f.dip * kPi / 180.0;
    const double xt = f.hanging_wall_right ? f.tip_x : f.width - f.tip_x;
    const double c = std::cos(dip), sn = std::sin(dip);
    const double reach = f.slip + 4 * g.rmax;
    std::vector<Disc> footwall, hanging;
    add_row(footwall, -4 * g.rmax, -rb, xt - rb, -rb, rb);                       // footwall top
    add_row(footwall, xt - rb * sn + rb * c, -rb * c - rb * sn,                  // footwall fault face,
            xt + reach * c - rb * sn, -reach * sn - rb * c, rb);                 // offset into the footwall
    add_row(hanging, xt + rb, -rb, f.width + f.slip * c + 4 * g.rmax, -rb, rb);  // hanging-wall top
    auto mirror = [&](std::vector<Disc>& v) {
        if (!f.hanging_wall_right)
            for (auto& d : v) d.x = f.width - d.x;
    };
    mirror(footwall);
    mirror(hanging);

    // ---- pregrowth: discs deposited one at a time onto the basement up to the section height
    // (dense and overlap-free; settled under gravity before faulting)
    std::vector<Disc> basement = footwall;
    basement.insert(basement.end(), hanging.begin(), hanging.end());
    Random rng(spec.seed);
    DepositionLimits lim;
    lim.x_left = 0;
    lim.x_right = f.width;
    lim.sea_level = f.height;
    const RadiusDraw draw(g.rmin, g.rmax, f.radius_classes);
    std::vector<Disc> cover = deposit(basement, lim, draw.sizes(), [&] { return draw.next(rng); });
    if (cover.empty()) {  // no element fits: refuse rather than fault a section without a cover
        const bool narrow = f.width < 2 * g.rmin;
        throw ConfigError(
            spec.source_file, narrow ? "fault_fold.width" : "fault_fold.height", num(narrow ? f.width : f.height),
            "room for at least one cover element (diameter " + num(2 * g.rmin) + " m at this resolution)");
    }

    std::vector<Disc> all = cover;
    all.insert(all.end(), footwall.begin(), footwall.end());
    all.insert(all.end(), hanging.begin(), hanging.end());
    std::vector<double> density;
    for (const auto& m : spec.materials) density.push_back(m.density);
    const int cover_material = material_index(spec, f.cover, "fault_fold.cover");
    density.push_back(spec.materials[cover_material].density);  // basement discs: mass is never used
    std::vector<int> material(all.size(), cover_material);
    for (std::size_t i = cover.size(); i < all.size(); ++i) material[i] = g.basement_material;
    HostState h = make_particles(all, density, material);
    for (std::size_t i = cover.size(); i < all.size(); ++i)
        h.body(i) = i < cover.size() + footwall.size() ? g.footwall : g.hanging_wall;

    // ---- pair rules: the scene's table plus the basement, which grips what it touches (bonds)
    const int nm = static_cast<int>(spec.materials.size());
    const std::vector<PairRule> base = pair_rule_table(spec);
    std::vector<PairRule> rules(static_cast<std::size_t>(nm + 1) * (nm + 1));
    for (int a = 0; a <= nm; ++a)
        for (int b = 0; b <= nm; ++b) {
            PairRule r;
            if (a < nm && b < nm) {
                r = base[static_cast<std::size_t>(a) * nm + b];
                r.c0 *= cohesion_scale(f.resolution);  // core/spec/resolution.hpp
            } else {
                const int other = a < nm ? a : b;
                r.kn = spec.materials[other < nm ? other : 0].kn;
                r.eps_b = f.grip_eps_b;
                r.bond = (a == nm && b == nm) ? 0 : 1;
            }
            rules[static_cast<std::size_t>(a) * (nm + 1) + b] = r;
        }

    // ---- walls: smooth sides; the far side moves with the hanging wall
    const double kn = spec.materials[cover_material].kn;
    const double lo = -f.height, hi = 3 * f.height;
    std::vector<WallSegment> walls{{0.0, lo, 0.0, hi, kn, f.hanging_wall_right ? -1 : g.hanging_wall},
                                   {f.width, lo, f.width, hi, kn, f.hanging_wall_right ? g.hanging_wall : -1}};
    std::vector<Body> bodies{{0, 0, 0, 0}, {0, 0, 0, 0}};  // velocities set when faulting starts

    scene.engine = std::make_unique<Engine>(engine_params(spec), h, rules, nm + 1, walls, bodies);
    choose_time_step(scene, "start");
    scene.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return scene;
}

namespace {

//! Runs the fault-fold stages; one instance per run.
class FaultFoldRunner {
public:
    FaultFoldRunner(Scene& scene, RunDirectory& dir, const Provenance& prov, bool quiet, bool resumed)
        : scene_(scene), e_(*scene.engine), f_(scene.spec.fault_fold), g_(fault_fold_geometry(scene.spec)), dir_(dir),
          prov_(prov), progress_(quiet ? 0.0 : scene.spec.output.progress_every), quiet_(quiet),
          rng_(scene.spec.seed ^ 0x9e3779b97f4a7c15ULL),
          clock_(scene.spec.output.checkpoint_every_slip, scene.spec.output.checkpoint_every_wall),
          thermo_(dir.path(), scene.spec.output.thermo_every, true, resumed ? scene.engine->step_count() : -1)
    {
    }

    //! Adds the wall time and engine steps until the end of the enclosing scope to `stage`.
    auto timed(const char* stage)
    {
        return time_stage(stages_, stage, [this] { return e_.step_count(); });
    }

    //! From the start, or (resume) from a checkpoint whose engine state is already restored.
    void run(const Checkpoint* resume)
    {
        if (resume) {
            restore_schedule(*resume);
        } else {
            note("fault-fold scene '" + scene_.spec.name + "', resolution " + to_string(f_.resolution) + " (radii " +
                 num(g_.rmin) + "-" + num(g_.rmax) + " m, layers " + num(g_.layer_thickness) + " m), " +
                 std::to_string(e_.state().n) + " elements before settling, dt = " + num(scene_.dt) +
                 " s (critical step estimates " + both_estimates(scene_) + ")");
            settle_t0_ = e_.time();
            stages_.add("deposition", scene_.build_seconds);
        }
        if (phase_ == Phase::settle) {
            settle("settle", f_.settle_time, f_.settle_max_speed, true);
            int bonds = 0;
            {
                const auto t = timed("bonding");
                SettledBonding step;
                step.layer_thickness = g_.layer_thickness;  // from the basement top, y = 0
                if (f_.merge_top_sliver) step.adjust_layers = [this] { merge_top_sliver(); };
                step.bond = true;
                step.tolerance = g_.bond_tolerance;
                step.label = "after bonding";
                bonds = layer_and_bond(scene_, step);
            }
            sea_level_ = surface_height() + f_.sea_level_offset;
            next_layer_ = static_cast<int>(std::ceil(f_.height / g_.layer_thickness)) + 1;
            note("pregrowth: " + std::to_string(count_free()) + " elements, " + std::to_string(bonds) +
                 " bonds, sea level " + num(sea_level_) + " m, dt = " + num(scene_.dt) + " s (critical " +
                 num(scene_.critical.dt) + " s, " + step_estimate_name(scene_.spec.time.estimate) + "; " +
                 both_estimates(scene_) + ")");
            note(bonded_blocks_line());
            snapshot();
            start_fault();
        }
        fault();
        // before the "done:" line: the last line of a finished run's log is "done: ..." (resume, ensembles)
        note(stages_.summary() + (resume ? " (since the resume)" : ""));
        note("done: slip " + num(slip()) + " m, " + std::to_string(count_free()) + " elements, " +
             std::to_string(count_broken(e_.bonds())) + " of " + std::to_string(e_.bonds().count) + " bonds broken, " +
             std::to_string(e_.step_count()) + " steps, wall time " + Progress::clock(progress_.elapsed()) + ", " +
             std::to_string(e_.rebuild_count()) + " neighbour-list rebuilds (one every " +
             std::to_string(e_.step_count() / std::max(1L, static_cast<long>(e_.rebuild_count()))) + " steps)");
    }

private:
    double slip() const
    {
        const Body& b = e_.bodies()[g_.hanging_wall];
        return std::hypot(b.dx, b.dy);
    }

    //! fault_fold.merge_top_sliver: the top layer joins the one below when the surface lies less than half
    //! a layer above its base (layers are assigned by centre height, so it holds one element or two).
    void merge_top_sliver()
    {
        const double t = g_.layer_thickness;
        const double surface = surface_height();  // copies the state to the host: once
        const int top = static_cast<int>(std::floor(surface / t));
        const double thick = surface - top * t;
        if (top < 1 || thick >= 0.5 * t) return;
        const int moved = merge_layers_from(e_.state(), top);
        if (moved > 0)
            note("top layer " + std::to_string(top) + " (" + num(thick) + " m thick, under half a layer): its " +
                 std::to_string(moved) + " elements join layer " + std::to_string(top - 1) + " before bonding");
    }

    //! Whether bonding left each layer in one piece (repro/bonded_blocks.hpp), as a log line.
    std::string bonded_blocks_line() const
    {
        const Frame fr = frame_of(scene_, "bonded");
        int layers = 0;
        const std::vector<int> group = free_element_layers(fr, layers);
        return bonded_blocks_summary(bonded_blocks(fr, group, layers));
    }

    int count_free() const { return stratadem::count_free(e_.state()); }

    void note(const std::string& line)
    {
        dir_.log(line);
        if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
    }

    // ---- checkpoints: the schedule ("run.*") beside the engine state ----------------------------

    void save_schedule(Checkpoint& c) const
    {
        c.put("run.kind", "fault_fold");
        c.put("run.phase", static_cast<int>(phase_));
        c.put("run.settle_done", static_cast<std::int64_t>(settle_done_));
        c.put("run.settle_t0", settle_t0_);
        c.f64["run.next"] = {next_snap_, next_frame_, next_growth_, clock_.next()};
        c.put("run.sea_level", sea_level_);
        c.put("run.next_layer", next_layer_);
        c.put("run.rng", rng_.state());
    }

    void restore_schedule(const Checkpoint& c)
    {
        if (c.str("run.kind") != "fault_fold")
            throw std::runtime_error("checkpoint '" + c.source + "' is not of a fault-fold run");
        phase_ = c.int32("run.phase") == 0 ? Phase::settle : Phase::fault;
        settle_done_ = static_cast<long>(c.int64("run.settle_done"));
        settle_t0_ = c.real("run.settle_t0");
        const auto& next = c.f64s("run.next");
        if (next.size() != 4) throw std::runtime_error("checkpoint '" + c.source + "': bad run.next");
        next_snap_ = next[0], next_frame_ = next[1], next_growth_ = next[2];
        clock_.set_next(next[3]);
        sea_level_ = c.real("run.sea_level");
        next_layer_ = c.int32("run.next_layer");
        if (!rng_.set_state(c.str("run.rng")))
            throw std::runtime_error("checkpoint '" + c.source + "': run.rng is not a random generator state");
    }

    //! Writes a checkpoint when one is due (between chunks of steps, after the events).
    //! Also when a SIGINT or SIGTERM asked the run to stop: then it ends here, after the checkpoint.
    void maybe_checkpoint()
    {
        const int signal = interrupt_signal();
        if (!signal && !clock_.due(slip())) return;
        std::string file;
        {
            const auto t = timed("checkpoints");
            clock_.written(slip());
            Checkpoint c;
            save_schedule(c);
            file = write_run_checkpoint(scene_, dir_, prov_, c);
        }
        dir_.log(stages_.summary() + " so far, at slip " + num(slip()) + " m, " + std::to_string(count_free()) +
                 " elements");  // a long run's breakdown before it ends
        if (signal) stop_interrupted(scene_, dir_, signal, "slip " + num(slip()) + " m", file);
    }

    //! Bodies paused until quasi-static (every free speed < max_speed) or `duration` s. The first
    //! settling is `resumable`: its progress is part of the schedule and it may write checkpoints.
    void settle(const std::string& name, double duration, double max_speed, bool resumable = false)
    {
        const auto t = timed(resumable ? "settle" : "growth settle");
        e_.set_bodies_moving(false);
        const long nsteps = static_cast<long>(std::ceil(duration / scene_.dt));
        long local_done = 0;
        long& done = resumable ? settle_done_ : local_done;
        const double t0 = resumable ? settle_t0_ : e_.time();
        progress_.start_stage(name);
        while (done < nsteps) {
            e_.run(std::min(100L, nsteps - done));
            done += 100;
            thermo_.maybe_write(e_, name.c_str(), slip());
            progress_.update(name, e_.time() - t0, duration, "s", e_.step_count(), model_state());
            if (fastest_particle(e_.state()).speed < max_speed) break;
            if (resumable) maybe_checkpoint();
        }
        const double fastest = fastest_particle(e_.state()).speed;
        std::string line = name + ": " + num(e_.time() - t0) + " s, max speed " + num(fastest) + " m/s";
        if (!(fastest < max_speed) && max_speed > 0) {
            line += "; stopped at the bound of " + num(duration) + " s with " +
                    std::to_string(count_faster(max_speed)) + " of " + std::to_string(count_free()) +
                    " free elements still faster than " + num(max_speed) + " m/s";
            if (resumable) line += " (a longer fault_fold.settle_time lets the pack come to rest before bonding)";
        }
        if (resumable)
            note(line);  // the pregrowth settle, once a run: worth a line on the terminal too
        else
            dir_.log(line);
    }

    std::function<ProgressState()> model_state() const
    {
        return [this] { return progress_state(e_); };
    }

    int count_faster(double speed) const { return stratadem::count_faster(e_.state(), speed); }

    //! Median over columns (2 r_max wide) of the highest disc top of the cover.
    double surface_height() const
    {
        const HostState h = to_host(e_.state());
        const double w = 2 * g_.rmax;
        const int nb = std::max(1, static_cast<int>(f_.width / w));
        std::vector<double> top(nb, -1e300);
        for (int i = 0; i < h.n; ++i) {
            if (h.body(i) >= 0) continue;
            const int b = std::clamp(static_cast<int>(h.x(i, 0) / w), 0, nb - 1);
            top[b] = std::max(top[b], h.x(i, 1) + h.radius(i));
        }
        std::sort(top.begin(), top.end());
        return top[nb / 2];
    }

    void snapshot()
    {
        const auto t = timed("snapshots");
        Frame fr = frame_of(scene_, "slip " + num(std::round(slip())) + " m");
        fr.slip = slip();
        fr.sea_level = sea_level_;
        const std::string file = dir_.write_snapshot(fr, prov_);
        char name[64];  // the same names as `stratadem render` gives
        std::snprintf(name, sizeof name, "figures/snap_%04zu.png", dir_.snapshot_files().size() - 1);
        const std::filesystem::path fig = std::filesystem::path(dir_.path()) / name;
        std::filesystem::create_directories(fig.parent_path());
        render_frame(fr, fig.string(), fault_fold_figure_options(scene_.spec, false, false));
        dir_.log("snapshot " + file + ", figure " + fig.string());
    }

    void light_frame()
    {
        const auto t = timed("frames");
        Frame fr = frame_of(scene_, "frame");
        fr.slip = slip();
        fr.sea_level = sea_level_;
        fr.vx.assign(fr.vx.size(), 0.0);  // light frames: positions, layers and bonds are what metrics need
        fr.vy.assign(fr.vy.size(), 0.0);
        dir_.write_frame(fr, prov_);
    }

    //! A growth layer deposited into the accommodation space and settled.
    void deposit_growth()
    {
        {
            const auto t = timed("growth deposition");
            if (!add_growth_layer()) return;
        }
        settle("settle-growth", f_.deposit_settle_time, f_.deposit_settle_speed);
        e_.set_bodies_moving(true);
    }

    //! Deposits growth elements up to sea level; false when none fit.
    bool add_growth_layer()
    {
        const HostState h = to_host(e_.state());
        std::vector<Disc> existing = discs_of(h);
        const auto& walls = e_.walls();
        DepositionLimits lim;
        lim.x_left = std::min(walls[0].ax, walls[1].ax);
        lim.x_right = std::max(walls[0].ax, walls[1].ax);
        lim.sea_level = sea_level_;
        const RadiusDraw draw(g_.rmin, g_.rmax, f_.radius_classes);
        const std::vector<Disc> added = deposit(existing, lim, draw.sizes(), [&] { return draw.next(rng_); });
        if (added.empty()) return false;
        const bool lithified = f_.growth == Growth::lithified;
        const int mat = material_index(scene_.spec, lithified ? f_.cover : f_.growth_material);
        std::vector<double> density;
        for (const auto& m : scene_.spec.materials) density.push_back(m.density);
        HostState extra = make_particles(added, density, std::vector<int>(added.size(), mat));
        const std::int64_t first = e_.id_limit();
        const int package = slip() < f_.early_late_slip ? 1 : 2;
        for (int i = 0; i < extra.n; ++i) {
            extra.id(i) = first + i;
            extra.layer(i) = next_layer_;
            extra.package(i) = package;
        }
        ++next_layer_;
        e_.append_particles(extra);
        int bonds = 0;
        if (lithified) bonds = e_.create_bonds(g_.bond_tolerance, first);
        dir_.log("deposited " + std::to_string(extra.n) + " growth elements (layer " + std::to_string(next_layer_ - 1) +
                 ", package " + std::to_string(package) + ", " + std::to_string(bonds) + " bonds) at slip " +
                 num(slip()) + " m");
        return true;
    }

    void start_fault()
    {
        e_.set_body_velocity(g_.hanging_wall, f_.slip_rate * g_.slip_dx, f_.slip_rate * g_.slip_dy);
        e_.set_bodies_moving(true);
        next_snap_ = f_.snapshot_every;
        next_frame_ = f_.frame_every;
        next_growth_ = f_.growth == Growth::none ? 1e300 : g_.growth_interval;
        phase_ = Phase::fault;
    }

    void fault()
    {
        const double ds = f_.slip_rate * scene_.dt;  // slip per step, m
        double& next_snap = next_snap_;
        double& next_frame = next_frame_;
        double& next_growth = next_growth_;
        progress_.start_stage("fault");
        while (slip() < f_.slip - 0.5 * ds) {
            const double next = std::min({next_snap, next_frame, next_growth, f_.slip});
            const long n = std::max(1L, std::min(200L, static_cast<long>(std::ceil((next - slip()) / ds - 1e-9))));
            {
                const auto t = timed("fault steps");
                e_.run(n);
                thermo_.maybe_write(e_, "fault", slip());
                progress_.set_run_progress(slip(), f_.slip);
                progress_.update("fault", slip(), f_.slip, "m slip", e_.step_count(), model_state());
            }
            const double s = slip() + 0.5 * ds;
            if (s >= next_growth) {
                deposit_growth();
                next_growth += g_.growth_interval;
            }
            if (s >= next_frame) {
                light_frame();
                next_frame += f_.frame_every;
            }
            if (s >= next_snap || slip() >= f_.slip - 0.5 * ds) {
                snapshot();
                next_snap += f_.snapshot_every;
            }
            if (slip() < f_.slip - 0.5 * ds) maybe_checkpoint();
        }
        progress_.update("fault", slip(), f_.slip, "m slip", e_.step_count(), model_state(), true);
    }

    Scene& scene_;
    Engine& e_;
    const FaultFoldSpec& f_;
    FaultFoldGeometry g_;
    RunDirectory& dir_;
    const Provenance& prov_;
    Progress progress_;
    bool quiet_;
    Random rng_;
    double sea_level_ = 0;
    int next_layer_ = 0;
    // the schedule (saved in checkpoints)
    enum class Phase { settle = 0, fault = 1 } phase_ = Phase::settle;
    long settle_done_ = 0;                                     //!< steps of the first settling done
    double settle_t0_ = 0;                                     //!< model time it began, s
    double next_snap_ = 0, next_frame_ = 0, next_growth_ = 0;  //!< m of slip
    CheckpointClock clock_;
    StageClock stages_;  //!< wall time by stage, for the last log line
    ThermoLog thermo_;
};

}  // namespace

void run_fault_fold(Scene& scene, RunDirectory& dir, const Provenance& prov, bool quiet, const Checkpoint* resume)
{
    FaultFoldRunner(scene, dir, prov, quiet, resume != nullptr).run(resume);
}

}  // namespace stratadem
