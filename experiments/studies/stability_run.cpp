#include "experiments/studies/stability_run.hpp"

#include "core/spec/config_error.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/snapshot_io.hpp"
#include "experiments/scenes/fault_fold.hpp"
#include "experiments/scenes/scene_run.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/energy_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

std::string scene_path(const std::string& dir, const std::string& file)
{
    return (fs::path(dir) / file).string();
}

//! Runs the stages of a generic scene (settle, bonds after settling, run) and samples energy, bonds
//! and speeds every `sample_every` steps.
class CaseDriver {
public:
    CaseDriver(Scene& scene, CaseResult& r, int sample_every, double dt_factor)
        : scene_(scene), e_(*scene.engine), r_(r), rules_(pair_rule_table(scene.spec)),
          nmat_(static_cast<int>(scene.spec.materials.size())), every_(std::max(1, sample_every)), factor_(dt_factor)
    {
        apply_factor();
        r_.particles = e_.state().n;
        r_.energy = true;
        const EnergyBudget b = energy_budget(e_, rules_, nmat_);
        r_.e0 = r_.e_max = r_.e_end = b.total();
        g_min_ = g_max_ = b.gravity;
    }

    void run()
    {
        const StagesSpec& st = scene_.spec.stages;
        if (st.settle_time > 0) {
            e_.set_bodies_moving(false);
            stage(st.settle_time, st.settle_max_speed);
            if (finish_generic_settle(scene_) >= 0) apply_factor();
        }
        if (st.run_time > 0) {
            e_.set_bodies_moving(true);
            stage(st.run_time, 0.0);
        }
    }

    //! Final bookkeeping, also after the guard stopped the run.
    void finish()
    {
        r_.steps = e_.step_count();
        r_.model_time = e_.time();
        r_.e_scale = ke_max_ + el_max_ + (g_max_ - g_min_);
    }

private:
    void apply_factor()
    {
        r_.dt_critical = scene_.critical.dt;
        if (factor_ > 0) {  // study only: past the build check and the re-estimate at rebuilds
            e_.set_time_step(factor_ * scene_.critical.dt);
            e_.check_time_step(StepCheck{});
        }
        r_.dt = e_.params().dt;
    }

    void sample()
    {
        const EnergyBudget b = energy_budget(e_, rules_, nmat_);
        const double total = b.total();
        r_.e_end = total;
        r_.e_max = std::max(r_.e_max, total);
        if (!std::isfinite(total)) r_.e_max = total;
        ke_max_ = std::max(ke_max_, b.kinetic);
        el_max_ = std::max(el_max_, b.elastic());
        g_min_ = std::min(g_min_, b.gravity);
        g_max_ = std::max(g_max_, b.gravity);
        r_.max_speed = std::max(r_.max_speed, fastest_particle(e_.state()).speed);
        r_.bonds = e_.bonds().count;
        if (r_.bonds > 0) {
            r_.broken = count_broken(e_.bonds());
            if (r_.broken > 0 && r_.first_break_step < 0) r_.first_break_step = e_.step_count();
            if (r_.broken == r_.bonds && r_.all_broken_step < 0) r_.all_broken_step = e_.step_count();
        }
    }

    void stage(double duration, double stop_speed)
    {
        const long nsteps = static_cast<long>(std::ceil(duration / e_.params().dt - 1e-9));
        for (long done = 0; done < nsteps;) {
            const long n = std::min<long>(every_, nsteps - done);
            e_.run(n);
            done += n;
            sample();
            if (stop_speed > 0 && fastest_particle(e_.state()).speed < stop_speed) break;
        }
    }

    Scene& scene_;
    Engine& e_;
    CaseResult& r_;
    std::vector<PairRule> rules_;
    int nmat_;
    int every_;
    double factor_;
    double ke_max_ = 0, el_max_ = 0, g_min_ = 0, g_max_ = 0;
};

//! Reads, builds and runs a generic scene with the driver; refusals and the guard go into r.
//! Returns the scene when it ran (to compare final states), else an empty one.
Scene run_engine(const StabilityCase& c, const std::string& file, CaseResult& r)
{
    Scene scene;
    try {
        scene = build_scene(read_scene(file, c.overrides, std::nullopt));
    } catch (const ConfigError& e) {
        r.outcome = "refused";
        r.message = e.what();
        return {};
    }
    CaseDriver d(scene, r, c.sample_every, c.dt_factor);
    try {
        d.run();
        r.outcome = "stable";
    } catch (const GuardError& e) {
        r.outcome = "guard";
        r.message = e.what();
    } catch (const ConfigError& e) {
        r.outcome = "refused";
        r.message = e.what();
    }
    d.finish();
    return scene;
}

//! Runs fn with this process's stderr sent to `file`; returns what was written.
template <class Fn> std::string with_stderr_to(const std::string& file, Fn&& fn)
{
    std::fflush(stderr);
    const int saved = ::dup(2);
    std::FILE* f = std::fopen(file.c_str(), "w");
    if (f) ::dup2(::fileno(f), 2);
    fn();
    std::fflush(stderr);
    if (saved >= 0) {
        ::dup2(saved, 2);
        ::close(saved);
    }
    if (f) std::fclose(f);
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

//! The last line of `text` that contains `what`, from `what` on (newline trimmed).
std::string line_with(const std::string& text, const std::string& what)
{
    std::istringstream in(text);
    std::string line, found;
    while (std::getline(in, line)) {
        const auto k = line.find(what);
        if (k != std::string::npos) found = line.substr(k + what.size());
    }
    return found;
}

void run_command_case(const StabilityCase& c, const std::string& file, const std::string& case_dir, CaseResult& r)
{
    SceneRunRequest o;
    o.scene_file = file;
    o.overrides = c.overrides;
    o.out = (fs::path(case_dir) / "run").string();
    o.quiet = true;
    o.command_line = "stratadem run " + file;
    std::error_code ec;
    fs::remove_all(o.out, ec);
    if (c.dt_explicit_factor > 0) {  // time.dt = factor x the estimate of this very scene
        try {
            const Scene probe = build_scene(read_scene(file, c.overrides, std::nullopt));
            char v[64];
            std::snprintf(v, sizeof v, "time.dt=%.9g", c.dt_explicit_factor * probe.critical.dt);
            o.overrides.push_back(v);
            r.dt_critical = probe.critical.dt;
            r.dt = c.dt_explicit_factor * probe.critical.dt;
        } catch (const std::exception& e) {
            r.outcome = "failed";
            r.message = std::string("could not build the scene to find its estimate: ") + e.what();
            return;
        }
    }
    for (const auto& s : o.overrides) o.command_line += " --set " + s;
    const std::string err =
        with_stderr_to((fs::path(case_dir) / "stderr.txt").string(), [&] { r.exit_status = exit_code(run_scene(o)); });
    r.run_directory_left = fs::exists(o.out, ec);
    const bool done = status_is(r.exit_status, ExitStatus::done);
    const bool refused = status_is(r.exit_status, ExitStatus::bad_input);
    const bool guard = status_is(r.exit_status, ExitStatus::guard);
    r.outcome = done ? "stable" : refused ? "refused" : guard ? "guard" : "failed";
    if (refused) r.message = line_with(err, "error: ");
    if (guard) r.message = line_with(err, "stopped: ");
    if (!done && r.message.empty()) r.message = err;
    if (!done) return;
    // what the run left: the last snapshot (speeds, steps) and the depositions of the log
    std::vector<fs::path> snaps;
    for (const auto& p : fs::directory_iterator(fs::path(o.out) / "snapshots", ec)) snaps.push_back(p.path());
    std::sort(snaps.begin(), snaps.end());
    if (!snaps.empty()) {
        const Frame f = read_snapshot(snaps.back().string());
        r.steps = f.step;
        r.model_time = f.time;
        r.particles = static_cast<int>(f.x.size());
        for (std::size_t i = 0; i < f.x.size(); ++i)
            if (f.body[i] < 0) r.max_speed = std::max(r.max_speed, std::hypot(f.vx[i], f.vy[i]));
        r.bonds = static_cast<int>(f.bond_a.size());
        r.broken = static_cast<int>(std::count(f.bond_broken.begin(), f.bond_broken.end(), 1));
    }
    std::ifstream log(fs::path(o.out) / "log.txt");
    std::string line, deposits;
    int ndep = 0;
    while (std::getline(log, line)) {
        const auto k = line.find("deposited ");
        if (k == std::string::npos) continue;
        ++ndep;
        deposits += (deposits.empty() ? "" : ", ") + line.substr(k + 10, line.find(' ', k + 10) - (k + 10));
    }
    std::ostringstream m;
    m << "slip done; final max free speed " << r.max_speed << " m/s";
    if (ndep > 0)
        m << "; " << ndep << " non-empty depositions, elements " << deposits;
    else if (c.name.find("deposit") != std::string::npos)
        m << "; every deposition found no room (0 elements)";
    r.message = m.str();
}

void run_offset_case(const StabilityCase& c, const std::string& dir, CaseResult& r)
{
    const Scene far = run_engine(c, scene_path(dir, c.scene), r);
    if (r.outcome != "stable") return;
    CaseResult ref;
    StabilityCase rc = c;
    const Scene near = run_engine(rc, scene_path(dir, c.reference), ref);
    if (ref.outcome != "stable") {
        r.outcome = "failed";
        r.message = "the reference scene did not run: " + ref.outcome + " " + ref.message;
        return;
    }
    const Frame a = frame_of(far, "final"), b = frame_of(near, "final");
    if (a.x.size() != b.x.size()) {
        r.outcome = "failed";
        r.message = "the scene and its reference have different particle counts";
        return;
    }
    double worst = 0;
    for (std::size_t i = 0; i < a.x.size(); ++i)
        worst = std::max({worst, std::fabs(a.x[i] - c.offset - b.x[i]), std::fabs(a.y[i] - c.offset - b.y[i])});
    r.offset_error = worst;
    std::ostringstream m;
    m.precision(3);
    const double speed =
        far.spec.bodies.empty() ? 0.0 : std::hypot(far.spec.bodies[0].velocity.x, far.spec.bodies[0].velocity.y);
    const double ulp = std::nextafter(c.offset, 2 * c.offset) - c.offset;
    m << "slip increment " << speed * r.dt << " m per step = " << speed * r.dt / ulp << " x the spacing of doubles at "
      << c.offset << " m (" << ulp << " m)";
    r.message = m.str();
}

}  // namespace

TrialStart::TrialStart(const SceneSpec& spec) : spec_(spec)
{
    if (!fault_fold()) return;
    Scene scene = build_fault_fold(spec_);
    Engine& e = *scene.engine;
    const FaultFoldSpec& f = spec_.fault_fold;
    const FaultFoldGeometry g = fault_fold_geometry(spec_);
    e.set_bodies_moving(false);
    const long nsteps = static_cast<long>(std::ceil(f.settle_time / scene.dt));
    for (long done = 0; done < nsteps; done += 100) {
        e.run(std::min(100L, nsteps - done));
        if (fastest_particle(e.state()).speed < f.settle_max_speed) break;
    }
    assign_layers_by_height(e, 0.0, g.layer_thickness);
    e.create_bonds(g.bond_tolerance);
    e.save(settled_);
}

Scene TrialStart::make() const
{
    Scene scene = fault_fold() ? build_fault_fold(spec_) : build_scene(spec_);
    if (fault_fold()) {
        scene.engine->restore(settled_);
        choose_time_step(scene, "after bonding");
    }
    scene.engine->check_time_step(StepCheck{});
    return scene;
}

FactorRun run_at(const TrialStart& start, double factor, long steps, bool criterion)
{
    FactorRun out;
    out.factor = factor;
    Scene scene = start.make();
    Engine& e = *scene.engine;
    e.set_time_step(factor * scene.critical.dt);
    const long s0 = e.step_count();
    // the criterion of unbounded: the energy (generic scenes) or the fastest free speed (fault fold,
    // whose basement pair rules are the builder's, not the scene's table)
    const bool by_speed = start.fault_fold();
    const std::vector<PairRule> rules = by_speed ? std::vector<PairRule>{} : pair_rule_table(start.spec());
    const int nmat = static_cast<int>(start.spec().materials.size());
    const double e0 = by_speed ? 0.0 : energy_budget(e, rules, nmat).total();
    const double v_limit = std::max(1.0, 100 * fastest_particle(e.state()).speed);
    out.outcome = "stable";
    try {
        for (long done = 0; done < steps; done += 10) {
            e.run(std::min(10L, steps - done));
            if (!criterion) continue;
            if (by_speed) {
                const double v = fastest_particle(e.state()).speed;
                if (!(v <= v_limit)) out.outcome = "unbounded";
            } else {
                const double en = energy_budget(e, rules, nmat).total();
                if (!std::isfinite(en) || en > 1e3 * std::fabs(e0)) out.outcome = "unbounded";
            }
            if (out.outcome != "stable") break;
        }
    } catch (const GuardError& err) {
        out.outcome = "guard";
        out.message = err.what();
    }
    out.steps = e.step_count() - s0;
    return out;
}

bool bounded_at(const SceneSpec& spec, double factor, long steps)
{
    return run_at(TrialStart(spec), factor, steps).outcome == "stable";
}

OnsetScan scan_onset(const SceneSpec& spec, long steps, double lo, double hi, double resolution)
{
    return scan_onset(TrialStart(spec), steps, lo, hi, resolution);
}

OnsetScan scan_onset(const TrialStart& start, long steps, double lo, double hi, double resolution)
{
    constexpr int kStartIterations = 3000;
    OnsetScan s;
    {
        const Scene scene = start.make();
        s.estimate = scene.critical.dt;
        s.local = scene.engine->critical_step(start.spec().time.min_coordination, StepEstimate::local).dt;
        s.global = scene.engine->critical_step(start.spec().time.min_coordination, StepEstimate::global).dt;
        s.power = 2.0 / std::sqrt(scene.engine->stiffness_eigenvalue(kStartIterations));
    }
    const auto bounded = [&](double f) { return run_at(start, f, steps).outcome == "stable"; };
    while (!bounded(lo) && lo > 1e-3) {
        hi = lo;
        lo *= 0.5;
        ++s.trials;
    }
    while (bounded(hi) && hi < 64) {
        lo = hi;
        hi *= 2;
        ++s.trials;
    }
    s.trials += 2;
    while (hi - lo > resolution) {
        const double mid = 0.5 * (lo + hi);
        (bounded(mid) ? lo : hi) = mid;
        ++s.trials;
    }
    s.stable = lo;
    s.unstable = hi;
    return s;
}

namespace {

//! "estimate X s (local L s, global G s, power iteration P s)"
std::string estimates_text(const OnsetScan& s)
{
    std::ostringstream m;
    m.precision(5);
    m << "estimate " << s.estimate << " s (local " << s.local << " s = " << s.local / s.global << " x global "
      << s.global << " s; power iteration " << s.power << " s = " << s.power / s.estimate << " x estimate)";
    return m.str();
}

void record_scan(const StabilityCase& c, const OnsetScan& s, CaseResult& r)
{
    r.outcome = "stable";
    r.onset_stable = s.stable;
    r.onset_unstable = s.unstable;
    r.dt_critical = s.estimate;
    r.dt_local = s.local;
    r.dt_global = s.global;
    r.dt_power = s.power;
    r.steps = c.onset_steps;
    std::ostringstream m;
    m.precision(5);
    m << "bounded at " << s.stable << " x estimate, blows up at " << s.unstable << " x (" << s.trials << " trials of "
      << c.onset_steps << " steps; " << estimates_text(s) << ")";
    r.message = m.str();
}

void run_margin_case(const StabilityCase& c, const SceneSpec& spec, CaseResult& r)
{
    const TrialStart start(spec);
    record_scan(c, scan_onset(start, c.onset_steps), r);
    std::ostringstream m;
    m << r.message;
    for (std::size_t k = 0; k < c.margin_factors.size(); ++k) {
        // the first (below the estimate) must stay bounded; the others run until the guard stops them
        const FactorRun f = k == 0 ? run_at(start, c.margin_factors[k], c.margin_first_steps)
                                   : run_at(start, c.margin_factors[k], c.margin_steps, false);
        m << "; " << f.factor
          << " x: " << (f.outcome == "guard" ? f.message : f.outcome + " for " + std::to_string(f.steps) + " steps");
        r.margin.push_back(f);
    }
    r.message = m.str();
}

}  // namespace

CaseResult run_stability_case(const StabilityCase& c, const std::string& dir, const std::string& case_dir)
{
    CaseResult r;
    r.name = c.name;
    std::error_code ec;
    fs::create_directories(case_dir, ec);
    try {
        switch (c.mode) {
        case CaseMode::engine:
            run_engine(c, scene_path(dir, c.scene), r);
            break;
        case CaseMode::command:
            run_command_case(c, scene_path(dir, c.scene), case_dir, r);
            break;
        case CaseMode::offset:
            run_offset_case(c, dir, r);
            break;
        case CaseMode::onset:
            record_scan(c, scan_onset(read_scene(scene_path(dir, c.scene), c.overrides, std::nullopt), c.onset_steps),
                        r);
            break;
        case CaseMode::margin:
            run_margin_case(c, read_scene(scene_path(dir, c.scene), c.overrides, std::nullopt), r);
            break;
        }
    } catch (const std::exception& e) {
        r.outcome = "failed";
        r.message = e.what();
    }
    return r;
}

}  // namespace stratadem
