//! \file error_time_study.cpp  The error-vs-time study (see error_time_study.hpp).
#include "experiments/studies/error_time_study.hpp"

#include "core/io/atomic_file.hpp"
#include "core/spec/resolution.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/text_file.hpp"
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/python_script.hpp"
#include "repro/error_vs_time.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

//! A level as given on the command line, checked against the scene.
struct StudyLevel {
    std::string name, slug;  //!< "coarse:0.25:0.35", "coarse_0.25_0.35"; ":local:5", "_local_5" when set
    fs::path ensemble_dir;   //!< --ensemble LEVEL=DIR; empty: OUT/levels/SLUG
    std::string resolution;
    double slip_rate = 0, safety = 0;
    StepEstimate estimate = StepEstimate::global;  //!< time.estimate
    double growth_settle_s = 0;                    //!< fault_fold.deposit_settle_time, s of model time
    std::vector<std::string> sets;                 //!< the --set arguments that make the level
};

//! What a level leaves out: the scene's own values (after --set).
struct LevelDefaults {
    double safety = 0;
    StepEstimate estimate = StepEstimate::global;
    double growth_settle_s = 0;
};

//! The keys a level sets; --set may not give them too.
constexpr const char* kLevelKeys[] = {"fault_fold.resolution", "fault_fold.slip_rate", "time.safety", "time.estimate",
                                      "fault_fold.deposit_settle_time"};

//! A number of a level's field: > 0, or >= 0 with `zero_ok`; throws naming the level, the field and the bound.
double parse_field(const std::string& text, const std::string& whole, const char* what, bool zero_ok = false)
{
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end || !std::isfinite(v) || !(zero_ok ? v >= 0 : v > 0))
        throw std::invalid_argument("level '" + whole + "': " + what + " '" + text + "' must be a number " +
                                    (zero_ok ? ">= 0" : "> 0"));
    return v;
}

//! Parses RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]]; what is left out is the scene's. The name and slug
//! name the estimate and the growth settle only when one of them differs from the scene's, so a
//! level written with the scene's own values is the same level (and folder) as one without them.
StudyLevel parse_level(const std::string& text, const LevelDefaults& scene)
{
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() < 2 || parts.size() > 5)
        throw std::invalid_argument("level '" + text + "': expected RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]], e.g. " +
                                    "coarse:0.25:0.35 or medium:1:0.35:local:5 (resolution coarse|medium|paper, slip " +
                                    "rate in m/s, time-step safety factor, time.estimate global|local, growth " +
                                    "settle fault_fold.deposit_settle_time in s)");
    StudyLevel l;
    try {
        l.resolution = to_string(parse_resolution(parts[0]));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("level '" + text + "': " + e.what());
    }
    l.slip_rate = parse_field(parts[1], text, "slip rate (m/s)");
    l.safety = parts.size() >= 3 ? parse_field(parts[2], text, "time-step safety") : scene.safety;
    if (l.safety > 1) throw std::invalid_argument("level '" + text + "': time-step safety must be in (0, 1]");
    const std::string estimate = parts.size() >= 4 ? parts[3] : step_estimate_name(scene.estimate);
    if (estimate != "global" && estimate != "local")
        throw std::invalid_argument("level '" + text + "': time-step estimate '" + estimate +
                                    "' must be global or local");
    l.estimate = estimate == "local" ? StepEstimate::local : StepEstimate::global;
    l.growth_settle_s =
        parts.size() >= 5 ? parse_field(parts[4], text, "growth settle (s)", true) : scene.growth_settle_s;
    l.name = l.resolution + ":" + printf_g(l.slip_rate) + ":" + printf_g(l.safety);
    l.slug = l.resolution + "_" + printf_g(l.slip_rate) + "_" + printf_g(l.safety);
    l.sets = {"fault_fold.resolution=" + l.resolution, "fault_fold.slip_rate=" + printf_g(l.slip_rate),
              "time.safety=" + printf_g(l.safety)};
    if (l.estimate != scene.estimate || l.growth_settle_s != scene.growth_settle_s) {
        l.name += ":" + estimate + ":" + printf_g(l.growth_settle_s);
        l.slug += "_" + estimate + "_" + printf_g(l.growth_settle_s);
        l.sets.push_back("time.estimate=" + estimate);
        l.sets.push_back("fault_fold.deposit_settle_time=" + printf_g(l.growth_settle_s));
    }
    return l;
}

//! Writes `table` between the marker lines of the Markdown file `doc`, or appends it with them.
void splice(const std::string& doc, const std::string& table)
{
    std::string text = read_text_file(doc);
    const std::string begin = kErrorTimeTableBegin, end = kErrorTimeTableEnd;
    const auto b = text.find(begin), e = text.find(end);
    const std::string block = begin + "\n" + table + end;
    if (b != std::string::npos && e != std::string::npos && e > b)
        text.replace(b, e + end.size() - b, block);
    else
        text += (text.empty() || text.back() == '\n' ? "" : "\n") + block + "\n";
    write_file_atomically(doc, text);
}

//! What the study runs and compares: the request checked against the scene.
struct StudyPlan {
    std::string scene_name;
    double slip_end = 0;  //!< the scene's fault_fold.slip, m
    LevelDefaults defaults;
    std::vector<StudyLevel> levels;
    std::vector<ErrorMetric> metrics;
    int reference = -1;  //!< index in `levels` of --reference; < 0: none given
    std::string binary;  //!< the stratadem binary of the ensembles
    fs::path dir;        //!< OUT
};

//! The scene's name, final slip and level defaults, every level (each refused unless the scene reads with
//! its --set) and the metrics, into `p`; bad_input, with its message, for the first refused.
ExitStatus read_scene_and_levels(const ErrorTimeStudyRequest& o, StudyPlan& p)
{
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.first_seed);
        if (!spec.fault_fold.enabled)
            return error_time_study_error(ExitStatus::bad_input,
                                          "'" + o.scene_file + "' is not a fault-fold scene (no [fault_fold] table)");
        p.scene_name = spec.name;
        p.slip_end = spec.fault_fold.slip;
        p.defaults = {spec.time.safety, spec.time.estimate, spec.fault_fold.deposit_settle_time};
        std::set<std::string> names;
        for (const std::string& t : o.levels) {
            StudyLevel l = parse_level(t, p.defaults);
            if (!names.insert(l.name).second)
                return error_time_study_error(ExitStatus::bad_input,
                                              "level '" + t + "' is given twice (as " + l.name + ")");
            std::vector<std::string> sets = o.overrides;
            sets.insert(sets.end(), l.sets.begin(), l.sets.end());
            (void)read_scene(o.scene_file, sets, o.first_seed);  // refuses a level the scene cannot run
            p.levels.push_back(l);
        }
        for (const std::string& m : o.metrics) p.metrics.push_back(parse_error_metric(m));
        for (const std::string& e : o.ensembles) {
            const auto eq = e.find('=');
            if (eq == std::string::npos || eq + 1 == e.size())
                throw std::invalid_argument("--ensemble '" + e + "': expected LEVEL=DIR");
            const std::string name = parse_level(e.substr(0, eq), p.defaults).name;
            auto it =
                std::find_if(p.levels.begin(), p.levels.end(), [&](const StudyLevel& l) { return l.name == name; });
            if (it == p.levels.end())
                throw std::invalid_argument("--ensemble '" + e + "': its level is not one of --levels");
            it->ensemble_dir = e.substr(eq + 1);
        }
        if (!o.ensembles.empty() && !o.report_only)
            throw std::invalid_argument("--ensemble reads existing ensembles: it needs --report-only");
    } catch (const std::exception& e) {
        return error_time_study_error(ExitStatus::bad_input, e.what());
    }
    if (p.levels.size() < 2)
        return error_time_study_error(ExitStatus::bad_input,
                                      "--levels needs at least 2 levels (got " + std::to_string(p.levels.size()) + ")");
    return ExitStatus::done;
}

//! The index of --reference among the levels, into `p` (none when it is not given); bad_input when it is
//! not a level or not one of them.
ExitStatus find_reference(const ErrorTimeStudyRequest& o, StudyPlan& p)
{
    if (o.reference.empty()) return ExitStatus::done;
    try {
        const std::string name = parse_level(o.reference, p.defaults).name;
        for (std::size_t i = 0; i < p.levels.size(); ++i)
            if (p.levels[i].name == name) p.reference = static_cast<int>(i);
    } catch (const std::exception& e) {
        return error_time_study_error(ExitStatus::bad_input, std::string("--reference: ") + e.what());
    }
    if (p.reference < 0)
        return error_time_study_error(ExitStatus::bad_input,
                                      "--reference '" + o.reference + "' is not one of --levels");
    return ExitStatus::done;
}

//! The default metrics at every 250 m of slip up to `slip_end`.
std::vector<ErrorMetric> metrics_every_250_m(double slip_end)
{
    std::vector<double> slips;
    for (double s = 250; s <= slip_end + 1e-6; s += 250) slips.push_back(s);
    return default_error_metrics(slips);
}

//! The binary of the ensembles (failed when /proc/self/exe is unreadable) and OUT with its levels/, logs/
//! and figures/, created (bad_input when one cannot be), into `p`.
ExitStatus prepare_folder(const ErrorTimeStudyRequest& o, StudyPlan& p)
{
    try {
        p.binary = o.binary.empty() ? current_executable() : o.binary;
    } catch (const std::exception& e) {
        return error_time_study_error(ExitStatus::failed, e.what());
    }
    p.dir = o.out.empty() ? fs::path("runs") / (p.scene_name + "-error-vs-time") : fs::path(o.out);
    for (const char* sub : {"levels", "logs", "figures"}) {
        std::error_code ec;
        fs::create_directories(p.dir / sub, ec);
        if (ec)
            return error_time_study_error(ExitStatus::bad_input,
                                          "cannot create '" + (p.dir / sub).string() + "': " + ec.message());
    }
    return ExitStatus::done;
}

//! The plan of the study from the request: scene and levels, reference, metrics, folder; the first refusal's
//! status (its message printed) when there is one.
ExitStatus plan_study(const ErrorTimeStudyRequest& o, StudyPlan& p)
{
    ExitStatus s = read_scene_and_levels(o, p);
    if (s == ExitStatus::done) s = find_reference(o, p);
    if (s != ExitStatus::done) return s;
    if (p.metrics.empty()) p.metrics = metrics_every_250_m(p.slip_end);
    return prepare_folder(o, p);
}

//! The command line of the `stratadem ensemble` child that runs (or resumes) level `l` in its folder.
std::vector<std::string> ensemble_args(const ErrorTimeStudyRequest& o, const StudyPlan& p, const StudyLevel& l)
{
    std::vector<std::string> args{p.binary,
                                  "ensemble",
                                  o.scene_file,
                                  "--seeds",
                                  std::to_string(o.seeds),
                                  "--first-seed",
                                  std::to_string(o.first_seed),
                                  "-j",
                                  std::to_string(o.jobs)};
    for (const auto* list : {&o.overrides, &l.sets})
        for (const std::string& s : *list) args.insert(args.end(), {"--set", s});
    // the study compares metrics.json's metrics: no trishear fits or interface slip, so its levels cost and
    // write what they did before
    args.insert(args.end(), {"--out", (p.dir / "levels" / l.slug).string(), "--quiet", "--no-trishear",
                             "--no-interface-slip", "--no-cover-faults"});
    return args;
}

//! How running the levels ended: `stop` when the study ends at once with `status` (an ensemble refused its
//! input or folder, or could not be started); else `status` is failed when a level's ensemble failed.
struct LevelsRun {
    ExitStatus status = ExitStatus::done;
    bool stop = false;
};

//! Runs every level's ensemble in turn, each with its log in logs/ and a progress line on stderr (unless
//! quiet); a failed ensemble is reported and the next level runs.
LevelsRun run_level_ensembles(const ErrorTimeStudyRequest& o, const StudyPlan& p)
{
    LevelsRun run;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < p.levels.size(); ++i) {
        const StudyLevel& l = p.levels[i];
        const std::vector<std::string> args = ensemble_args(o, p, l);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!o.quiet)
            std::fprintf(stderr, "error-vs-time: level %zu/%zu %s (%d seeds), elapsed %s\n", i + 1, p.levels.size(),
                         l.name.c_str(), o.seeds, Progress::clock(el).c_str());
        const std::string log = (p.dir / "logs" / (l.slug + ".txt")).string();
        ChildOutcome r;
        try {
            r = run_child(args, log, 1e9);
        } catch (const std::exception& e) {
            return {error_time_study_error(ExitStatus::failed, e.what()), true};
        }
        if (status_is(r.status, ExitStatus::bad_input))
            return {error_time_study_error(ExitStatus::bad_input, "the ensemble of level " + l.name +
                                                                      " refused its input or folder; see " + log),
                    true};
        if (!status_is(r.status, ExitStatus::done)) {
            std::fprintf(stderr, "stratadem study error-vs-time: level %s: ensemble exited with status %d; see %s\n",
                         l.name.c_str(), r.status, log.c_str());
            run.status = ExitStatus::failed;
        }
    }
    return run;
}

//! Level `l` as its ensemble folder holds it: its ensemble.json (null, and reported, when there is none) and
//! each finished member's wall time and cost; `status` becomes failed when the ensemble is missing or incomplete.
ErrorLevel read_level(const ErrorTimeStudyRequest& o, const StudyPlan& p, const StudyLevel& l, ExitStatus& status)
{
    ErrorLevel e;
    e.name = l.name;
    e.resolution = l.resolution;
    e.slip_rate = l.slip_rate;
    e.safety = l.safety;
    e.estimate = l.estimate;
    e.growth_settle_s = l.growth_settle_s;
    const fs::path ld = l.ensemble_dir.empty() ? p.dir / "levels" / l.slug : l.ensemble_dir;
    e.ensemble = json::parse(read_text_file(ld / "ensemble.json"), nullptr, false);
    if (e.ensemble.is_discarded() || !e.ensemble.is_object()) {
        std::fprintf(stderr, "stratadem study error-vs-time: level %s has no ensemble.json in %s\n", l.name.c_str(),
                     ld.c_str());
        e.ensemble = json();
        status = ExitStatus::failed;
    } else if (!e.ensemble.value("complete", false)) {
        status = ExitStatus::failed;
    }
    for (int k = 0; k < o.seeds; ++k) {
        double w = 0, steps = 0;
        const std::string seed = "seed-" + std::to_string(o.first_seed + static_cast<std::uint64_t>(k));
        const fs::path run = fs::exists(ld / "members" / seed) ? ld / "members" / seed : ld / seed;  // kept: seed-K/
        if (parse_done_line((run / "log.txt").string(), w, steps)) {
            e.wall_s.push_back(w);
            e.element_steps.push_back(steps);
        }
    }
    return e;
}

//! The comparison of the levels against the reference (--reference, else the default), with the study's
//! scene, overrides and seeds.
json compare_levels(const ErrorTimeStudyRequest& o, const StudyPlan& p, const std::vector<ErrorLevel>& levels)
{
    ErrorStudyCriteria crit;
    crit.tolerance = o.tolerance;
    crit.noise_factor = o.noise_factor;
    const std::size_t reference =
        p.reference >= 0 ? static_cast<std::size_t>(p.reference) : default_reference_level(levels);
    json cmp = compare_error_levels(levels, reference, p.metrics, crit);
    cmp["scene"] = o.scene_file;
    cmp["scene_name"] = p.scene_name;
    cmp["overrides"] = o.overrides;
    cmp["seeds"] = o.seeds;
    cmp["first_seed"] = o.first_seed;
    return cmp;
}

//! The report's Markdown below its title: the scene, overrides and seeds, then the tables of `cmp`.
std::string report_markdown(const ErrorTimeStudyRequest& o, const json& cmp)
{
    std::ostringstream md;
    md << "Scene `" << o.scene_file << "`";
    for (const auto& s : o.overrides) md << " `--set " << s << "`";
    md << "; " << o.seeds << " seeds (" << o.first_seed << " … "
       << o.first_seed + static_cast<std::uint64_t>(o.seeds - 1) << ") per level.\n\n"
       << error_vs_time_markdown(cmp);
    return md.str();
}

//! Writes error-vs-time.json and .md (and the tables into --doc), prints their paths, plots, and prints the
//! recommended level; failed when a file could not be written, else `status`.
ExitStatus write_report(const ErrorTimeStudyRequest& o, const StudyPlan& p, const std::vector<ErrorLevel>& levels,
                        ExitStatus status)
{
    json cmp = compare_levels(o, p, levels);  // not const: operator[] of a missing key inserts null, never asserts
    const std::string md = report_markdown(o, cmp);
    const std::string png = (p.dir / "figures" / "error_vs_time.png").string();
    try {
        write_file_atomically((p.dir / "error-vs-time.json").string(), cmp.dump(1) + "\n");
        write_file_atomically((p.dir / "error-vs-time.md").string(),
                              "# Error against wall time: " + p.scene_name + "\n\n" + md);
        if (!o.doc.empty()) splice(o.doc, md);
    } catch (const std::exception& e) {
        return error_time_study_error(ExitStatus::failed, e.what());
    }
    std::printf("%s\n%s\n", (p.dir / "error-vs-time.json").c_str(), (p.dir / "error-vs-time.md").c_str());
    if (run_python_script("study error-vs-time", "plot_error_time.py", {(p.dir / "error-vs-time.json").string(), png},
                          (p.dir / "logs" / "plot_error_time.txt").string()))
        std::printf("%s\n", png.c_str());
    std::printf("recommended: %s (%s)\n", cmp["recommendation"]["level"].get<std::string>().c_str(),
                cmp["recommendation"]["why"].get<std::string>().c_str());
    return status;
}

}  // namespace

ExitStatus run_error_time_study(const ErrorTimeStudyRequest& o)
{
    StudyPlan p;
    if (const ExitStatus s = plan_study(o, p); s != ExitStatus::done) return s;
    LevelsRun run;
    if (!o.report_only) run = run_level_ensembles(o, p);
    if (run.stop) return run.status;
    ExitStatus status = run.status;
    std::vector<ErrorLevel> levels;
    for (const StudyLevel& l : p.levels) levels.push_back(read_level(o, p, l, status));
    return write_report(o, p, levels, status);
}

const char* level_key_of(const std::string& set)
{
    for (const char* k : kLevelKeys)
        if (set.rfind(std::string(k) + "=", 0) == 0) return k;
    return nullptr;
}

std::string printf_g(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

ExitStatus error_time_study_error(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem study error-vs-time: error: %s\n", message.c_str());
    return status;
}

}  // namespace stratadem
