//! \file error_vs_time.cpp  Levels of an error-vs-time study against their reference (see error_vs_time.hpp).
#include "repro/json_number.hpp"
#include "repro/error_vs_time.hpp"

#include "core/spec/resolution.hpp"

#include "repro/ensemble.hpp"
#include "repro/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

using nlohmann::json;

namespace stratadem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const json& j, const char* key)
{
    if (!j.is_object()) return kNaN;
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

//! The statistics block of a metric in an ensemble.json (null when absent).
const json& stats_of(const json& ensemble, const ErrorMetric& m)
{
    static const json none;
    if (!ensemble.is_object()) return none;
    if (m.final) {
        const auto f = ensemble.find("final");
        if (f == ensemble.end() || !f->contains("metrics") || !(*f)["metrics"].contains(m.key)) return none;
        return (*f)["metrics"][m.key];
    }
    if (m.slip_m < 0) {
        const auto s = ensemble.find("summary");
        if (s == ensemble.end() || !s->contains(m.key)) return none;
        return (*s)[m.key];
    }
    const auto at = ensemble.find("at_slip");
    if (at == ensemble.end() || !at->is_array()) return none;
    for (const json& a : *at)
        if (std::abs(number(a, "slip_m") - m.slip_m) < 1e-6 && a.contains("metrics") && a["metrics"].contains(m.key))
            return a["metrics"][m.key];
    return none;
}

std::string unit_of(const ErrorMetric& m)
{
    for (const auto* list : {&ensemble_entry_metrics(), &ensemble_summary_metrics()})
        for (const EnsembleMetricInfo& k : *list)
            if (k.key == m.key) return k.unit;
    return "?";
}

double mean_of(const std::vector<double>& v)
{
    const SampleStatistics s = describe_sample(v);
    return s.n ? s.mean : kNaN;
}

std::string fmt(double v, const char* f = "%.3g")
{
    if (!std::isfinite(v)) return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string fmt_j(const json& v, const char* f = "%.3g")
{
    return v.is_number() ? fmt(v.get<double>(), f) : "–";
}

//! paper < medium < coarse (the order of core/spec/resolution.hpp); an unknown name last.
int resolution_rank(const std::string& r)
{
    const auto& names = resolution_names();
    return static_cast<int>(std::find(names.begin(), names.end(), r) - names.begin());
}

}  // namespace

std::vector<ErrorMetric> default_error_metrics(const std::vector<double>& slips)
{
    static const char* const entry_keys[] = {
        "max_limb_dip_p95_deg",  "top_limb_dip_p95_deg",  "max_tanh_limb_dip_deg",  "max_tanh_width_m",
        "max_monocline_width_m", "tip_height_envelope_m", "top_pregrowth_throw_m",  "max_syncline_width_m",
        "max_anticline_width_m", "growth1_t_min_ratio",   "growth1_t_max_ratio",    "growth1_expansion_index",
        "growth2_t_min_ratio",   "growth2_t_max_ratio",   "growth2_expansion_index"};
    static const char* const summary_keys[] = {"breach_slip_m", "propagation_to_slip",
                                               "max_syncline_width_after_breach_m",
                                               "max_anticline_width_after_breach_m"};
    std::vector<ErrorMetric> out;
    for (const double s : slips)
        for (const char* k : entry_keys) out.push_back({k, s});
    for (const char* k : summary_keys) out.push_back({k, -1});
    return out;
}

ErrorMetric parse_error_metric(const std::string& text)
{
    const auto at = text.find('@');
    ErrorMetric m;
    m.key = text.substr(0, at);
    const bool entry = at != std::string::npos;
    bool known = false;
    for (const EnsembleMetricInfo& k : entry ? ensemble_entry_metrics() : ensemble_summary_metrics())
        known |= k.key == m.key;
    if (!known)
        throw std::invalid_argument(
            "--metric '" + text + "': expected KEY (a summary metric) or KEY@SLIP (an entry " +
            "metric at a target slip in m) or KEY@final, with KEY one of the ensemble.json metrics " +
            "(docs/ensembles.md)");
    if (entry) {
        const std::string s = text.substr(at + 1);
        if (s == "final") {
            m.final = true;
            return m;
        }
        char* end = nullptr;
        m.slip_m = std::strtod(s.c_str(), &end);
        if (s.empty() || *end || !(m.slip_m >= 0))
            throw std::invalid_argument("--metric '" + text + "': after '@' expected a slip >= 0 (m) or 'final'");
    }
    return m;
}

std::size_t default_reference_level(const std::vector<ErrorLevel>& levels)
{
    std::size_t best = 0;
    for (std::size_t i = 1; i < levels.size(); ++i) {
        const ErrorLevel &a = levels[i], &b = levels[best];
        const auto key_a = std::make_tuple(resolution_rank(a.resolution), a.slip_rate, a.safety,
                                           a.estimate == StepEstimate::local, -a.growth_settle_s);
        const auto key_b = std::make_tuple(resolution_rank(b.resolution), b.slip_rate, b.safety,
                                           b.estimate == StepEstimate::local, -b.growth_settle_s);
        if (key_a < key_b) best = i;
    }
    return best;
}

json compare_error_levels(const std::vector<ErrorLevel>& levels, std::size_t reference,
                          const std::vector<ErrorMetric>& metrics, const ErrorStudyCriteria& c)
{
    if (reference >= levels.size()) throw std::invalid_argument("compare_error_levels: no such reference level");
    const ErrorLevel& ref = levels[reference];
    json out;
    out["format"] = "stratadem-error-vs-time-1";
    out["reference"] = ref.name;
    out["criteria"] = {{"tolerance", c.tolerance},
                       {"noise_factor", c.noise_factor},
                       {"definition",
                        "error = level mean - reference mean; allowance = max(noise_factor x reference sd, tolerance x "
                        "|reference mean|); a row is scored when the reference has n >= 2 and allowance > 0; score = "
                        "median of |error| / allowance over the scored rows (a scored row without a value counts as "
                        "infinite); rms = their root mean square; a level is within when its score <= 1; "
                        "recommended: the cheapest level (mean wall time per member) that is within"}};

    const double ref_wall = mean_of(ref.wall_s);
    json lv = json::array();
    for (const ErrorLevel& l : levels) {
        const double w = mean_of(l.wall_s);
        lv.push_back({{"name", l.name},
                      {"resolution", l.resolution},
                      {"slip_rate_m_s", l.slip_rate},
                      {"safety", l.safety},
                      {"estimate", step_estimate_name(l.estimate)},
                      {"growth_settle_s", l.growth_settle_s},
                      {"members", l.wall_s.size()},
                      {"wall_s", l.wall_s},
                      {"mean_wall_s", json_number(w)},
                      {"mean_element_steps", json_number(mean_of(l.element_steps))},
                      {"speedup_vs_reference", json_number(ref_wall / w)},
                      {"reference", &l == &ref}});
    }

    std::vector<std::vector<double>> ratios(levels.size());  // |error| / allowance of the scored rows
    std::vector<int> within(levels.size(), 0);
    json rows = json::array();
    for (const ErrorMetric& m : metrics) {
        const json& rs = stats_of(ref.ensemble, m);
        const double rn = number(rs, "n"), rmean = number(rs, "mean"), rsd = number(rs, "sd");
        const double allowance = std::max(c.noise_factor * (std::isfinite(rsd) ? rsd : 0.0),
                                          c.tolerance * (std::isfinite(rmean) ? std::abs(rmean) : 0.0));
        const bool is_scored = rn >= 2 && std::isfinite(rmean) && allowance > 0;
        json row;
        row["metric"] = m.key;
        row["slip_m"] = m.final ? json("final") : m.slip_m < 0 ? json("summary") : json(m.slip_m);
        row["unit"] = unit_of(m);
        row["reference"] = {{"n", std::isfinite(rn) ? rn : 0.0}, {"mean", json_number(rmean)}, {"sd", json_number(rsd)}};
        row["allowance"] = json_number(allowance);
        row["scored"] = is_scored;
        json per = json::array();
        for (std::size_t i = 0; i < levels.size(); ++i) {
            const json& s = stats_of(levels[i].ensemble, m);
            const double n = number(s, "n"), mean = number(s, "mean"), sd = number(s, "sd");
            const double err = mean - rmean;
            const double se = std::sqrt((std::isfinite(sd) && n > 0 ? sd * sd / n : 0.0) +
                                        (std::isfinite(rsd) && rn > 0 ? rsd * rsd / rn : 0.0));
            const double ratio = is_scored ? std::abs(err) / allowance : kNaN;
            const bool ok = is_scored && std::isfinite(ratio) && ratio <= 1.0;
            json e = {{"level", levels[i].name},
                      {"n", std::isfinite(n) ? n : 0.0},
                      {"mean", json_number(mean)},
                      {"sd", json_number(sd)},
                      {"error", json_number(err)},
                      {"error_se", json_number(se)},
                      {"error_over_allowance", json_number(ratio)},
                      {"within", ok}};
            if (is_scored && i != reference) {
                within[i] += ok;
                ratios[i].push_back(std::isfinite(ratio) ? ratio : std::numeric_limits<double>::infinity());
            }
            per.push_back(e);
        }
        row["levels"] = per;
        rows.push_back(row);
    }
    out["rows"] = rows;

    // the verdict per level and the cheapest level within
    int best = -1;
    for (std::size_t i = 0; i < levels.size(); ++i) {
        json& l = lv[i];
        if (i == reference) {
            l["score"] = 0.0;
            l["rms"] = 0.0;
            l["rows_scored"] = 0;
            l["rows_within"] = 0;
            l["rows_missing"] = 0;
            l["within"] = true;
            l["missing"] = false;
            continue;
        }
        std::vector<double> r = ratios[i];
        double sum_sq = 0;
        int missing = 0;
        for (const double x : r) {
            missing += !std::isfinite(x);
            sum_sq += std::isfinite(x) ? x * x : 0.0;
        }
        std::sort(r.begin(), r.end());  // the median of the ratios, +inf counted (sorted last)
        const std::size_t n = r.size();
        const double score = n == 0 ? kNaN : n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
        const bool ok = std::isfinite(score) && score <= 1.0;
        l["score"] = json_number(score);
        l["rms"] = missing || n == 0 ? json(nullptr) : json(std::sqrt(sum_sq / static_cast<double>(n)));
        l["rows_scored"] = n;
        l["rows_within"] = within[i];
        l["rows_missing"] = missing;
        l["within"] = ok;
        l["missing"] = missing > 0;
        const double w = mean_of(levels[i].wall_s);
        if (ok && std::isfinite(w) && (best < 0 || w < mean_of(levels[static_cast<std::size_t>(best)].wall_s)))
            best = static_cast<int>(i);
    }
    out["levels"] = lv;
    const std::size_t rec = best >= 0 ? static_cast<std::size_t>(best) : reference;
    const double rec_wall = mean_of(levels[rec].wall_s);
    const bool cheaper = best >= 0 && !(rec_wall >= ref_wall);
    std::string why;
    if (best < 0)
        why = "no other level is within the noise floor" + std::string(c.tolerance > 0 ? " / tolerance" : "") +
              ": only the reference " + ref.name + " is";
    else
        why = levels[rec].name + " is the cheapest level within the noise floor" +
              std::string(c.tolerance > 0 ? " / tolerance" : "") + " (score " + fmt(number(lv[rec], "score"), "%.2f") +
              ", " + std::to_string(within[rec]) + " of " + std::to_string(ratios[rec].size()) + " rows within)" +
              (cheaper ? ", " + fmt(ref_wall / rec_wall, "%.2g") + " x faster than the reference" : "");
    out["recommendation"] = {
        {"level", levels[rec].name}, {"is_reference", best < 0}, {"mean_wall_s", json_number(rec_wall)}, {"why", why}};
    return out;
}

std::string error_vs_time_markdown(const json& c)
{
    std::ostringstream os;
    const auto& lv = c["levels"];
    os << "Reference level: `" << c.value("reference", std::string("?")) << "`. "
       << "Error = level mean − reference mean; allowance = max(" << fmt_j(c["criteria"]["noise_factor"], "%g")
       << " × reference sd, " << fmt_j(c["criteria"]["tolerance"], "%g")
       << " × |reference mean|); score = median of |error| / allowance over the scored rows (RMS beside it); a "
          "level is within when its score ≤ 1.\n\n";
    os << "| level | resolution | slip rate (m/s) | safety | estimate | growth settle (s) | members | mean wall time "
          "(s) | "
          "element-steps | speed-up | score | RMS | rows within | within |\n"
       << "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
    for (const auto& l : lv) {
        const bool ref = l.value("reference", false);
        os << "| `" << l["name"].get<std::string>() << "`" << (ref ? " (reference)" : "") << " | "
           << l["resolution"].get<std::string>() << " | " << fmt_j(l["slip_rate_m_s"], "%g") << " | "
           << fmt_j(l["safety"], "%g") << " | " << l.value("estimate", std::string("global")) << " | "
           << fmt_j(l.value("growth_settle_s", json()), "%g") << " | " << l["members"].get<int>() << " | "
           << fmt_j(l["mean_wall_s"], "%.0f") << " | " << fmt_j(l["mean_element_steps"], "%.3g") << " | "
           << fmt_j(l["speedup_vs_reference"], "%.2f") << " | " << (ref ? "–" : fmt_j(l["score"], "%.2f")) << " | "
           << (ref                         ? "–"
               : l.value("missing", false) ? "∞ (missing)"
                                           : fmt_j(l["rms"], "%.2f"))
           << " | "
           << (ref ? std::string("–")
                   : std::to_string(l["rows_within"].get<int>()) + "/" + std::to_string(l["rows_scored"].get<int>()))
           << " | "
           << (ref                        ? "–"
               : l.value("within", false) ? "yes"
                                          : "no")
           << " |\n";
    }
    os << "\n**Recommended: `" << c["recommendation"]["level"].get<std::string>() << "`** — "
       << c["recommendation"]["why"].get<std::string>() << ".\n\n";
    os << "Per metric: the reference's mean ± sd (the noise floor), then each level's error and, in brackets, "
          "|error| / allowance (> 1 outside; – where the row is not scored or the level has no value).\n\n";
    os << "| metric | slip (m) | unit | reference mean ± sd (n) |";
    const std::size_t ref_i = [&] {
        for (std::size_t i = 0; i < lv.size(); ++i)
            if (lv[i].value("reference", false)) return i;
        return std::size_t{0};
    }();
    for (std::size_t i = 0; i < lv.size(); ++i)
        if (i != ref_i) os << " `" << lv[i]["name"].get<std::string>() << "` |";
    os << "\n|---|---:|---|---:|";
    for (std::size_t i = 0; i + 1 < lv.size(); ++i) os << "---:|";
    os << "\n";
    for (const auto& r : c["rows"]) {
        if (number(r["reference"], "n") == 0) continue;
        const auto& slip = r["slip_m"];
        os << "| " << r["metric"].get<std::string>() << " | "
           << (slip.is_string() ? slip.get<std::string>() : fmt_j(slip, "%g")) << " | " << r["unit"].get<std::string>()
           << " | " << fmt_j(r["reference"]["mean"]) << " ± " << fmt_j(r["reference"]["sd"], "%.2g") << " ("
           << fmt_j(r["reference"]["n"], "%g") << ")" << (r.value("scored", false) ? "" : " *") << " |";
        for (std::size_t i = 0; i < lv.size(); ++i) {
            if (i == ref_i) continue;
            const auto& e = r["levels"][i];
            std::string cell = e["error"].is_number() ? fmt(e["error"].get<double>(), "%+.3g") : "no value";
            if (e["error_over_allowance"].is_number()) cell += " (" + fmt_j(e["error_over_allowance"], "%.2f") + ")";
            os << " " << cell << " |";
        }
        os << "\n";
    }
    os << "\n\\* not scored (the reference has fewer than 2 values or no spread).\n";
    return os.str();
}

bool parse_done_line(const std::string& log_file, double& wall_s, double& element_steps)
{
    std::ifstream in(log_file);
    if (!in) return false;
    std::string line, done;
    while (std::getline(in, line))
        if (line.rfind("done:", 0) == 0) done = line;
    static const std::regex re(R"(([0-9]+) elements,.* ([0-9]+) steps, wall time ([0-9]+):([0-9]{2}):([0-9]{2}))");
    std::smatch m;
    if (done.empty() || !std::regex_search(done, m, re)) return false;
    element_steps = std::stod(m[1]) * std::stod(m[2]);
    wall_s = std::stod(m[3]) * 3600 + std::stod(m[4]) * 60 + std::stod(m[5]);
    return true;
}

}  // namespace stratadem
