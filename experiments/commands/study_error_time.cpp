//! \file study_error_time.cpp  `stratadem study error-vs-time` (see study_error_time.hpp).
#include "core/text_file.hpp"
#include "experiments/commands/study_error_time.hpp"

#include "core/atomic_file.hpp"
#include "core/resolution.hpp"
#include "core/scene_reader.hpp"
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/python_script.hpp"
#include "repro/error_vs_time.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

ExitStatus fail(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem study error-vs-time: error: %s\n", message.c_str());
    return status;
}

std::string g(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

//! A level as given on the command line, checked against the scene.
struct LevelSpec {
    std::string name, slug;  //!< "coarse:0.25:0.35", "coarse_0.25_0.35"; ":local:5", "_local_5" when set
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
LevelSpec parse_level(const std::string& text, const LevelDefaults& scene)
{
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() < 2 || parts.size() > 5)
        throw std::invalid_argument("level '" + text + "': expected RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]], e.g. " +
                                    "coarse:0.25:0.35 or medium:1:0.35:local:5 (resolution coarse|medium|paper, slip " +
                                    "rate in m/s, time-step safety factor, time.estimate global|local, growth " +
                                    "settle fault_fold.deposit_settle_time in s)");
    LevelSpec l;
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
    l.name = l.resolution + ":" + g(l.slip_rate) + ":" + g(l.safety);
    l.slug = l.resolution + "_" + g(l.slip_rate) + "_" + g(l.safety);
    l.sets = {"fault_fold.resolution=" + l.resolution, "fault_fold.slip_rate=" + g(l.slip_rate),
              "time.safety=" + g(l.safety)};
    if (l.estimate != scene.estimate || l.growth_settle_s != scene.growth_settle_s) {
        l.name += ":" + estimate + ":" + g(l.growth_settle_s);
        l.slug += "_" + estimate + "_" + g(l.growth_settle_s);
        l.sets.push_back("time.estimate=" + estimate);
        l.sets.push_back("fault_fold.deposit_settle_time=" + g(l.growth_settle_s));
    }
    return l;
}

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

}  // namespace

ExitStatus study_error_time_command(const StudyErrorTimeOptions& o)
{
    // ---- input ----------------------------------------------------------------------------------------
    if (o.seeds < 1)
        return fail(ExitStatus::bad_input, "--seeds must be at least 1 (got " + std::to_string(o.seeds) + ")");
    if (o.jobs < 1) return fail(ExitStatus::bad_input, "-j must be at least 1 (got " + std::to_string(o.jobs) + ")");
    if (!(o.tolerance >= 0) || !std::isfinite(o.tolerance))
        return fail(ExitStatus::bad_input,
                    "--tolerance must be a number >= 0 (a fraction of |reference mean|; got " + g(o.tolerance) + ")");
    if (!(o.noise_factor > 0) || !std::isfinite(o.noise_factor))
        return fail(ExitStatus::bad_input, "--noise-factor must be a number > 0 (got " + g(o.noise_factor) + ")");
    std::error_code ec;
    if (o.scene_file.empty() || !fs::is_regular_file(o.scene_file, ec))
        return fail(ExitStatus::bad_input, "scene file '" + o.scene_file + "' not found");
    for (const std::string& s : o.overrides)
        for (const char* k : kLevelKeys)
            if (s.rfind(std::string(k) + "=", 0) == 0)
                return fail(ExitStatus::bad_input,
                            "--set " + s + ": " + k +
                                " is set by each level (--levels RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]])");
    std::string scene_name;
    double slip_end = 0;
    LevelDefaults scene_defaults;
    std::vector<LevelSpec> specs;
    std::vector<ErrorMetric> metrics;
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.first_seed);
        if (!spec.fault_fold.enabled)
            return fail(ExitStatus::bad_input,
                        "'" + o.scene_file + "' is not a fault-fold scene (no [fault_fold] table)");
        scene_name = spec.name;
        slip_end = spec.fault_fold.slip;
        scene_defaults.safety = spec.time.safety;
        scene_defaults.estimate = spec.time.estimate;
        scene_defaults.growth_settle_s = spec.fault_fold.deposit_settle_time;
        std::set<std::string> names;
        for (const std::string& t : o.levels) {
            LevelSpec l = parse_level(t, scene_defaults);
            if (!names.insert(l.name).second)
                return fail(ExitStatus::bad_input, "level '" + t + "' is given twice (as " + l.name + ")");
            std::vector<std::string> sets = o.overrides;
            sets.insert(sets.end(), l.sets.begin(), l.sets.end());
            (void)read_scene(o.scene_file, sets, o.first_seed);  // refuses a level the scene cannot run
            specs.push_back(l);
        }
        for (const std::string& m : o.metrics) metrics.push_back(parse_error_metric(m));
    } catch (const std::exception& e) {
        return fail(ExitStatus::bad_input, e.what());
    }
    if (specs.size() < 2)
        return fail(ExitStatus::bad_input,
                    "--levels needs at least 2 levels (got " + std::to_string(specs.size()) + ")");
    int ref = -1;
    if (!o.reference.empty()) {
        try {
            const std::string name = parse_level(o.reference, scene_defaults).name;
            for (std::size_t i = 0; i < specs.size(); ++i)
                if (specs[i].name == name) ref = static_cast<int>(i);
        } catch (const std::exception& e) {
            return fail(ExitStatus::bad_input, std::string("--reference: ") + e.what());
        }
        if (ref < 0) return fail(ExitStatus::bad_input, "--reference '" + o.reference + "' is not one of --levels");
    }
    if (metrics.empty()) {
        std::vector<double> slips;
        for (double s = 250; s <= slip_end + 1e-6; s += 250) slips.push_back(s);
        metrics = default_error_metrics(slips);
    }
    std::string binary;
    try {
        binary = o.binary.empty() ? current_executable() : o.binary;
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    const fs::path dir = o.out.empty() ? fs::path("runs") / (scene_name + "-error-vs-time") : fs::path(o.out);
    for (const char* sub : {"levels", "logs", "figures"}) {
        fs::create_directories(dir / sub, ec);
        if (ec) return fail(ExitStatus::bad_input, "cannot create '" + (dir / sub).string() + "': " + ec.message());
    }

    // ---- run every level as an ensemble (resumable) ------------------------------------------------------
    ExitStatus status = ExitStatus::done;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < specs.size() && !o.report_only; ++i) {
        const LevelSpec& l = specs[i];
        std::vector<std::string> args{binary,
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
        args.insert(args.end(), {"--out", (dir / "levels" / l.slug).string(), "--quiet"});
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!o.quiet)
            std::fprintf(stderr, "error-vs-time: level %zu/%zu %s (%d seeds), elapsed %s\n", i + 1, specs.size(),
                         l.name.c_str(), o.seeds, Progress::clock(el).c_str());
        const std::string log = (dir / "logs" / (l.slug + ".txt")).string();
        ChildOutcome r;
        try {
            r = run_child(args, log, 1e9);
        } catch (const std::exception& e) {
            return fail(ExitStatus::failed, e.what());
        }
        if (status_is(r.status, ExitStatus::bad_input))
            return fail(ExitStatus::bad_input,
                        "the ensemble of level " + l.name + " refused its input or folder; see " + log);
        if (!status_is(r.status, ExitStatus::done)) {
            std::fprintf(stderr, "stratadem study error-vs-time: level %s: ensemble exited with status %d; see %s\n",
                         l.name.c_str(), r.status, log.c_str());
            status = ExitStatus::failed;
        }
    }

    // ---- read the levels and compare -----------------------------------------------------------------
    std::vector<ErrorLevel> levels;
    for (const LevelSpec& l : specs) {
        ErrorLevel e;
        e.name = l.name;
        e.resolution = l.resolution;
        e.slip_rate = l.slip_rate;
        e.safety = l.safety;
        e.estimate = l.estimate;
        e.growth_settle_s = l.growth_settle_s;
        const fs::path ld = dir / "levels" / l.slug;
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
            const fs::path run =
                ld / "members" / ("seed-" + std::to_string(o.first_seed + static_cast<std::uint64_t>(k)));
            if (parse_done_line((run / "log.txt").string(), w, steps)) {
                e.wall_s.push_back(w);
                e.element_steps.push_back(steps);
            }
        }
        levels.push_back(std::move(e));
    }
    ErrorStudyCriteria crit;
    crit.tolerance = o.tolerance;
    crit.noise_factor = o.noise_factor;
    const std::size_t reference = ref >= 0 ? static_cast<std::size_t>(ref) : default_reference_level(levels);
    json cmp = compare_error_levels(levels, reference, metrics, crit);
    cmp["scene"] = o.scene_file;
    cmp["scene_name"] = scene_name;
    cmp["overrides"] = o.overrides;
    cmp["seeds"] = o.seeds;
    cmp["first_seed"] = o.first_seed;

    std::ostringstream md;
    md << "Scene `" << o.scene_file << "`";
    for (const auto& s : o.overrides) md << " `--set " << s << "`";
    md << "; " << o.seeds << " seeds (" << o.first_seed << " … "
       << o.first_seed + static_cast<std::uint64_t>(o.seeds - 1) << ") per level.\n\n"
       << error_vs_time_markdown(cmp);
    const std::string png = (dir / "figures" / "error_vs_time.png").string();
    try {
        write_file_atomically((dir / "error-vs-time.json").string(), cmp.dump(1) + "\n");
        write_file_atomically((dir / "error-vs-time.md").string(),
                              "# Error against wall time: " + scene_name + "\n\n" + md.str());
        if (!o.doc.empty()) splice(o.doc, md.str());
    } catch (const std::exception& e) {
        return fail(ExitStatus::failed, e.what());
    }
    std::printf("%s\n%s\n", (dir / "error-vs-time.json").c_str(), (dir / "error-vs-time.md").c_str());
    if (run_python_script("study error-vs-time", "plot_error_time.py", {(dir / "error-vs-time.json").string(), png},
                          (dir / "logs" / "plot_error_time.txt").string()))
        std::printf("%s\n", png.c_str());
    std::printf("recommended: %s (%s)\n", cmp["recommendation"]["level"].get<std::string>().c_str(),
                cmp["recommendation"]["why"].get<std::string>().c_str());
    return status;
}

}  // namespace stratadem
