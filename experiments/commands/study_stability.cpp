#include "experiments/commands/study_stability.hpp"

#include "experiments/runtime/child_process.hpp"
#include "experiments/studies/stability_cases.hpp"
#include "experiments/studies/stability_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

json to_json(const CaseResult& r)
{
    json margin = json::array();
    for (const FactorRun& f : r.margin)
        margin.push_back({{"factor", f.factor}, {"outcome", f.outcome}, {"message", f.message}, {"steps", f.steps}});
    return {{"dt_local_s", r.dt_local},
            {"dt_global_s", r.dt_global},
            {"dt_power_s", r.dt_power},
            {"margin", margin},
            {"name", r.name},
            {"outcome", r.outcome},
            {"message", r.message},
            {"exit_status", r.exit_status},
            {"run_directory_left", r.run_directory_left},
            {"steps", r.steps},
            {"model_time_s", r.model_time},
            {"dt_s", r.dt},
            {"dt_critical_s", r.dt_critical},
            {"particles", r.particles},
            {"energy", r.energy},
            {"e0_J", r.e0},
            {"e_end_J", r.e_end},
            {"e_max_J", r.e_max},
            {"e_scale_J", r.e_scale},
            {"energy_growth", r.growth()},
            {"energy_drift", r.drift()},
            {"bonds", r.bonds},
            {"broken", r.broken},
            {"first_break_step", r.first_break_step},
            {"all_broken_step", r.all_broken_step},
            {"max_speed_m_s", r.max_speed},
            {"onset_stable", r.onset_stable},
            {"onset_unstable", r.onset_unstable},
            {"offset_error_m", r.offset_error},
            {"wall_s", r.wall_s},
            {"pass", r.pass},
            {"verdict", r.verdict}};
}

//! Non-finite numbers are written as null by nlohmann::json; read them back as NaN.
double number(const json& j, const char* k)
{
    const auto it = j.find(k);
    return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

CaseResult from_json(const json& j)
{
    CaseResult r;
    r.name = j.value("name", "");
    r.outcome = j.value("outcome", "failed");
    r.message = j.value("message", "");
    r.exit_status = j.value("exit_status", 0);
    r.run_directory_left = j.value("run_directory_left", false);
    r.steps = j.value("steps", 0L);
    r.model_time = number(j, "model_time_s");
    r.dt = number(j, "dt_s");
    r.dt_critical = number(j, "dt_critical_s");
    r.particles = j.value("particles", 0);
    r.energy = j.value("energy", false);
    r.e0 = number(j, "e0_J");
    r.e_end = number(j, "e_end_J");
    r.e_max = number(j, "e_max_J");
    r.e_scale = number(j, "e_scale_J");
    r.bonds = j.value("bonds", 0);
    r.broken = j.value("broken", 0);
    r.first_break_step = j.value("first_break_step", -1L);
    r.all_broken_step = j.value("all_broken_step", -1L);
    r.max_speed = number(j, "max_speed_m_s");
    r.onset_stable = number(j, "onset_stable");
    r.onset_unstable = number(j, "onset_unstable");
    r.offset_error = number(j, "offset_error_m");
    r.dt_local = number(j, "dt_local_s");
    r.dt_global = number(j, "dt_global_s");
    r.dt_power = number(j, "dt_power_s");
    if (j.contains("margin"))
        for (const json& f : j["margin"])
            r.margin.push_back(
                {number(f, "factor"), f.value("outcome", ""), f.value("message", ""), f.value("steps", 0L)});
    return r;
}

std::string find_scenes(const std::string& given)
{
    if (!given.empty()) return given;
    std::error_code ec;
    if (fs::is_directory("experiments/stability", ec)) return "experiments/stability";
    const std::string here = __FILE__;  // <source>/experiments/commands/study_stability.cpp
    const fs::path src = fs::path(here).parent_path().parent_path() / "stability";
    return fs::is_directory(src, ec) ? src.string() : "experiments/stability";
}

std::string fmt(const char* f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

//! A table cell: no '|' or newlines.
std::string cell(std::string s)
{
    for (auto& ch : s)
        if (ch == '\n' || ch == '\r') ch = ' ';
    std::string out;
    for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
}

const char* outcome_word(const std::string& o)
{
    if (o == "stable") return "ran stable";
    if (o == "refused") return "refused";
    if (o == "guard") return "stopped by the guard";
    return o.c_str();
}

//! "energy drift or error message" column.
std::string measured(const StabilityCase& c, const CaseResult& r)
{
    std::string s;
    if (r.energy && r.outcome == "stable" && c.max_growth >= 0)
        s = "energy drift " + fmt("%+.2e", r.drift()) + ", growth " + fmt("%.2e", r.growth()) + " (of " +
            fmt("%.3g", r.e_scale) + " J moved, " + std::to_string(r.steps) + " steps, dt " + fmt("%.4g", r.dt) +
            " s = " + fmt("%.3g", r.dt / r.dt_critical) + " x estimate)";
    if (!r.message.empty()) s += (s.empty() ? "" : "; ") + r.message;
    if (r.bonds > 0 && r.outcome == "stable")
        s += "; " + std::to_string(r.broken) + "/" + std::to_string(r.bonds) + " bonds broken";
    return s;
}

std::string markdown(const std::vector<StabilityCase>& cs, const std::vector<CaseResult>& rs)
{
    std::ostringstream m;
    int passed = 0;
    for (const auto& r : rs) passed += r.pass ? 1 : 0;
    m << "| Case | Setting | Expected | Outcome | Energy drift or message | Check | Wall time |\n";
    m << "|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rs.size(); ++k) {
        const auto& c = cs[k];
        const auto& r = rs[k];
        const bool scan = c.mode == CaseMode::onset || c.mode == CaseMode::margin;
        const std::string outcome = scan && r.outcome == "stable" ? "scanned" : outcome_word(r.outcome);
        m << "| `" << c.name << "` | " << cell(c.setting) << " | " << cell(c.expected) << " | " << outcome << " | "
          << cell(measured(c, r)) << " | " << (r.pass ? "**pass**" : "**FAIL**") << ": " << cell(r.verdict) << " | "
          << fmt("%.2f s", r.wall_s) << " |\n";
    }
    m << "\n" << passed << " of " << rs.size() << " cases pass.\n";
    return m.str();
}

void write_csv(const std::string& path, const std::vector<StabilityCase>& cs, const std::vector<CaseResult>& rs)
{
    std::ofstream f(path);
    auto q = [](std::string s) {
        std::string o = "\"";
        for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return o + "\"";
    };
    f << "case,setting,expected,outcome,energy_drift,energy_growth,onset_stable,onset_unstable,offset_error_m,message,"
         "pass,"
         "wall_s\n";
    f.precision(10);
    for (std::size_t k = 0; k < rs.size(); ++k) {
        const auto& r = rs[k];
        f << q(r.name) << "," << q(cs[k].setting) << "," << q(cs[k].expected) << "," << r.outcome << ","
          << (r.energy ? r.drift() : 0.0) << "," << (r.energy ? r.growth() : 0.0) << "," << r.onset_stable << ","
          << r.onset_unstable << "," << r.offset_error << "," << q(r.message) << "," << (r.pass ? 1 : 0) << ","
          << r.wall_s << "\n";
    }
}

//! Replaces the text between the marker lines of `doc` with `table` (appends the markers if absent).
void splice(const std::string& doc, const std::string& table)
{
    std::string text;
    {
        std::ifstream in(doc);
        std::stringstream ss;
        ss << in.rdbuf();
        text = ss.str();
    }
    const std::string begin = kStabilityTableBegin, end = kStabilityTableEnd;
    const auto b = text.find(begin), e = text.find(end);
    const std::string block = begin + "\n" + table + end;
    if (b != std::string::npos && e != std::string::npos && e > b)
        text = text.substr(0, b) + block + text.substr(e + end.size());
    else
        text += (text.empty() ? "" : "\n") + block + "\n";
    const std::string tmp = doc + ".tmp";
    std::ofstream(tmp) << text;
    fs::rename(tmp, doc);
}

ExitStatus run_child_side(const StudyStabilityOptions& o, const std::vector<StabilityCase>& cs)
{
    for (const auto& c : cs) {
        if (c.name != o.run_case) continue;
        const CaseResult r = run_stability_case(c, find_scenes(o.scenes), o.case_dir);
        const std::string file = (fs::path(o.case_dir) / "result.json").string();
        std::ofstream(file + ".tmp") << to_json(r).dump(2) << "\n";
        fs::rename(file + ".tmp", file);
        return ExitStatus::done;
    }
    std::fprintf(stderr, "stratadem study stability: error: no case '%s'\n", o.run_case.c_str());
    return ExitStatus::bad_input;
}

}  // namespace

ExitStatus study_stability_command(const StudyStabilityOptions& o)
{
    const std::vector<StabilityCase> all = stability_cases();
    if (!o.run_case.empty()) return run_child_side(o, all);
    if (o.list) {
        for (const auto& c : all)
            std::printf("%-32s %s -> %s\n", c.name.c_str(), c.setting.c_str(), c.expected.c_str());
        return ExitStatus::done;
    }
    std::vector<StabilityCase> cs;
    for (const auto& name : o.only) {
        bool found = false;
        for (const auto& c : all) found = found || c.name == name;
        if (!found) {
            std::fprintf(stderr, "stratadem study stability: error: --only '%s': no such case (see --list)\n",
                         name.c_str());
            return ExitStatus::bad_input;
        }
    }
    for (const auto& c : all)
        if (o.only.empty() || std::find(o.only.begin(), o.only.end(), c.name) != o.only.end()) cs.push_back(c);
    if (!(o.time_scale > 0)) {
        std::fprintf(stderr, "stratadem study stability: error: --time-scale must be > 0\n");
        return ExitStatus::bad_input;
    }
    const std::string scenes = find_scenes(o.scenes);
    std::error_code ec;
    fs::create_directories(fs::path(o.out) / "cases", ec);
    if (ec) {
        std::fprintf(stderr, "stratadem study stability: error: cannot create '%s': %s\n", o.out.c_str(),
                     ec.message().c_str());
        return ExitStatus::bad_input;
    }
    const std::string self = current_executable();
    std::vector<CaseResult> rs;
    int failed = 0;
    for (std::size_t k = 0; k < cs.size(); ++k) {
        const StabilityCase& c = cs[k];
        const fs::path dir = fs::path(o.out) / "cases" / c.name;
        fs::remove_all(dir, ec);
        fs::create_directories(dir, ec);
        const double limit = c.wall_limit_s * o.time_scale;
        const ChildOutcome ch = run_child(
            {self, "study", "stability", "--run-case", c.name, "--scenes", scenes, "--case-dir", dir.string()},
            (dir / "child.log").string(), limit);
        CaseResult r;
        std::ifstream in(dir / "result.json");
        if (ch.timed_out) {
            r.outcome = "timeout";
            r.message = "killed after the wall-time limit of " + fmt("%.0f", limit) + " s (a hang)";
        } else if (!in) {
            r.outcome = "crashed";
            r.message = "the case ended without a result (" + describe_status(ch.status) + "); see " +
                        (dir / "child.log").string();
        } else {
            try {
                r = from_json(json::parse(in));
            } catch (const std::exception& e) {
                r.outcome = "crashed";
                r.message = std::string("unreadable result: ") + e.what();
            }
        }
        r.name = c.name;
        r.wall_s = ch.wall_s;
        judge(c, r);
        failed += r.pass ? 0 : 1;
        std::fprintf(stderr, "[%zu/%zu] %-30s %-8s %s (%.1f s): %s\n", k + 1, cs.size(), c.name.c_str(),
                     r.pass ? "pass" : "FAIL", r.outcome.c_str(), r.wall_s, r.verdict.c_str());
        rs.push_back(r);
    }
    json j = json::array();
    for (const auto& r : rs) j.push_back(to_json(r));
    std::ofstream(fs::path(o.out) / "stability.json") << j.dump(2) << "\n";
    write_csv((fs::path(o.out) / "stability.csv").string(), cs, rs);
    const std::string table = markdown(cs, rs);
    std::ofstream(fs::path(o.out) / "stability.md") << table;
    if (!o.doc.empty()) splice(o.doc, table);
    std::fprintf(stderr, "stability study: %zu of %zu cases pass; table in %s\n", cs.size() - failed, cs.size(),
                 (fs::path(o.out) / "stability.md").string().c_str());
    return failed == 0 ? ExitStatus::done : ExitStatus::failed;
}

}  // namespace stratadem
