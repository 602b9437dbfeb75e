#include "experiments/commands/lab.hpp"

#include "core/spec/config_error.hpp"
#include "core/io/provenance.hpp"
#include "core/scene/scene_reader.hpp"
#include "experiments/rocklab/calibrate.hpp"
#include "experiments/rocklab/repose.hpp"
#include "experiments/rocklab/report.hpp"
#include "experiments/runtime/python_script.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "repro/statistics.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json stats_json(const std::vector<double>& xs)
{
    const SampleStatistics s = describe_sample(xs);
    return {{"n", s.n},
            {"mean", s.mean},
            {"sd", s.sd},
            {"min", s.min},
            {"max", s.max},
            {"ci95_low", s.ci_low},
            {"ci95_high", s.ci_high}};
}

//! Runs the tests of one kind on every seed and writes their files; returns the results JSON.
class LabRun {
public:
    LabRun(const LabOptions& o, const SceneSpec& spec, RunDirectory& dir) : o_(o), spec_(spec), dir_(dir) {}

    void note(const std::string& line)
    {
        dir_.log(line);
        if (!o_.quiet) std::fprintf(stderr, "%s\n", line.c_str());
    }

    LabProgress progress()
    {
        return [this](const std::string& line) { note(line); };
    }

    json header(int seeds) const
    {
        return {{"format", "stratadem-lab-1"},
                {"test", o_.test},
                {"scene", spec_.name},
                {"material", material_json(spec_.materials[material_index(spec_, spec_.lab.material, "lab.material")])},
                {"resolution", to_string(spec_.lab.resolution)},
                {"first_seed", spec_.seed},
                {"seeds", seeds}};
    }

    std::vector<std::uint64_t> seeds() const
    {
        std::vector<std::uint64_t> s;
        for (int k = 0; k < std::max(1, o_.seeds); ++k) s.push_back(spec_.seed + k);
        return s;
    }

    void write_curve(const std::string& name, const LoadTest& t)
    {
        fs::create_directories(fs::path(dir_.path()) / "curves");
        dir_.write_file("curves/" + name, curve_csv(t));
    }

    json ucs()
    {
        json out = header(std::max(1, o_.seeds));
        std::vector<double> young, peak;
        bool quasi_static = true;
        for (std::uint64_t seed : seeds()) {
            SceneSpec s = spec_;
            s.seed = seed;
            const LoadTest t = lab_ucs(s, progress());
            write_curve("ucs_seed" + std::to_string(seed) + ".csv", t);
            json j = load_test_json(t, spec_.lab.ke_ratio_max);
            j["seed"] = seed;
            out["tests"].push_back(j);
            young.push_back(t.young);
            peak.push_back(t.peak.stress);
            quasi_static = quasi_static && t.quasi_static;
            note(summary("seed " + std::to_string(seed), t));
        }
        out["young_modulus_Pa"] = stats_json(young);
        out["ucs_Pa"] = stats_json(peak);
        out["quasi_static"] = quasi_static;
        return out;
    }

    json biaxial()
    {
        json out = header(std::max(1, o_.seeds));
        std::vector<double> phi, c;
        bool quasi_static = true;
        for (std::uint64_t seed : seeds()) {
            SceneSpec s = spec_;
            s.seed = seed;
            const BiaxialSeries b = lab_biaxial(s, progress());
            json series;
            series["seed"] = seed;
            for (const LoadTest& t : b.tests) {
                char name[96];
                std::snprintf(name, sizeof name, "biaxial_seed%llu_s3_%gMPa.csv", static_cast<unsigned long long>(seed),
                              t.confining * 1e-6);
                write_curve(name, t);
                series["tests"].push_back(load_test_json(t, spec_.lab.ke_ratio_max));
                quasi_static = quasi_static && t.quasi_static;
                note(summary("seed " + std::to_string(seed), t));
            }
            series["mohr_coulomb"] = mohr_coulomb_json(b.fit);
            out["series"].push_back(series);
            phi.push_back(b.fit.phi_deg);
            c.push_back(b.fit.c);
            char line[200];
            std::snprintf(line, sizeof line, "seed %llu: Mohr-Coulomb phi = %.2f deg, c = %.3f MPa (R^2 = %.4f)",
                          static_cast<unsigned long long>(seed), b.fit.phi_deg, b.fit.c * 1e-6, b.fit.r2);
            note(line);
        }
        out["friction_angle_deg"] = stats_json(phi);
        out["cohesion_Pa"] = stats_json(c);
        out["quasi_static"] = quasi_static;
        return out;
    }

    static std::string summary(const std::string& who, const LoadTest& t)
    {
        char line[400];
        std::snprintf(line, sizeof line,
                      "%s, sigma3 %.3g MPa: peak %.4g MPa at strain %.4f, E %.4g GPa, broken %.1f%% at peak; "
                      "KE/elastic while loading <= %.2e (%s); %s",
                      who.c_str(), t.confining * 1e-6, t.peak.stress * 1e-6, t.peak.strain, t.young * 1e-9,
                      100 * t.rows[t.peak.index].broken_fraction, t.ke_ratio_max,
                      t.quasi_static ? "quasi-static" : "NOT quasi-static: load more slowly", t.stop_reason.c_str());
        return line;
    }

private:
    const LabOptions& o_;
    const SceneSpec& spec_;
    RunDirectory& dir_;
};

}  // namespace

namespace {

CalibrationRequest calibration_request(const LabOptions& o)
{
    CalibrationRequest r;
    r.targets = o.targets;
    r.vary = o.vary;
    r.tolerance = o.tolerance;
    r.max_evals = o.max_evals;
    r.seeds = o.seeds > 0 ? o.seeds : 3;
    r.command_line = o.command_line;
    return r;
}

}  // namespace

ExitStatus lab_command(const LabOptions& o)
{
    const std::string who = "stratadem lab " + o.test;
    SceneSpec spec;
    try {
        spec = read_scene(o.scene_file, o.overrides, o.seed);
        if (!spec.lab.enabled)
            throw ConfigError(o.scene_file, "lab", "(missing)", "a [lab] table (see experiments/lab/*.toml)");
        if (!o.material.empty()) {
            material_index(spec, o.material, "--material");
            spec.lab.material = o.material;
        }
        if (o.test == "calibrate") check_calibration_request(spec, calibration_request(o));
    } catch (const std::exception& err) {
        std::fprintf(stderr, "%s: error: %s\n", who.c_str(), err.what());
        return ExitStatus::bad_input;
    }
    const std::string out = o.out.empty() ? "runs/lab-" + spec.name + "-" + o.test : o.out;
    std::unique_ptr<RunDirectory> dir;
    try {
        dir = std::make_unique<RunDirectory>(out, spec.resolved_toml);
    } catch (const std::exception& err) {
        std::fprintf(stderr, "%s: error: %s\n", who.c_str(), err.what());
        return ExitStatus::bad_input;
    }
    const Provenance prov = make_provenance(spec.seed, spec.name, spec.resolved_toml, o.command_line);
    dir->log(provenance_text(prov));
    LabRun run(o, spec, *dir);
    ExitStatus status = ExitStatus::done;
    json results;
    try {
        if (o.test == "ucs")
            results = run.ucs();
        else if (o.test == "biaxial")
            results = run.biaxial();
        else if (o.test == "repose")
            results = repose_json(spec, run.progress());
        else
            status = run_calibration(spec, calibration_request(o), *dir, run.progress(), results);
        results["provenance"] = {{"revision", prov.git_revision}, {"command_line", o.command_line}};
        dir->write_file("results.json", results.dump(2) + "\n");
    } catch (const std::exception& err) {
        dir->log(std::string("failed: ") + err.what());
        std::fprintf(stderr, "%s: failed: %s\n(output so far kept in %s)\n", who.c_str(), err.what(), out.c_str());
        return ExitStatus::failed;
    }
    std::error_code ec;
    fs::create_directories(fs::path(out) / "figures", ec);
    run_python_script(who, "plot_lab.py", {(fs::path(out) / "results.json").string()},
                      (fs::path(out) / "plot_lab.log").string());
    if (!o.quiet) std::fprintf(stderr, "lab directory: %s\n", out.c_str());
    return status;
}

}  // namespace stratadem
