#include "experiments/rocklab/calibrate.hpp"

#include "core/spec/config_error.hpp"
#include "experiments/rocklab/report.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "repro/statistics.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace stratadem {
namespace {

using nlohmann::json;

const std::vector<std::string> kTargetKeys{"E", "ucs", "phi", "c"};
const std::vector<std::string> kParamKeys{"kn", "ks", "eps_b", "mu", "c0"};
const std::map<std::string, std::string> kDefaultParam{{"E", "kn"}, {"ucs", "eps_b"}, {"phi", "mu"}, {"c", "c0"}};
const std::map<std::string, std::string> kTargetUnit{{"E", "Pa"}, {"ucs", "Pa"}, {"phi", "degrees"}, {"c", "Pa"}};

struct Target {
    std::string key;
    double value = 0;
};

std::vector<Target> parse_targets(const CalibrationRequest& o)
{
    std::vector<Target> out;
    for (const std::string& t : o.targets) {
        const auto eq = t.find('=');
        const std::string key = t.substr(0, eq);
        const std::string expected = "key=value with key one of E (Pa), ucs (Pa), phi (degrees), c (Pa) and value > 0";
        if (eq == std::string::npos || std::find(kTargetKeys.begin(), kTargetKeys.end(), key) == kTargetKeys.end())
            throw ConfigError("command line", "--target", t, expected);
        std::size_t used = 0;
        double v = 0;
        try {
            v = std::stod(t.substr(eq + 1), &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != t.size() - eq - 1 || !std::isfinite(v) || v <= 0)
            throw ConfigError("command line", "--target", t, expected);
        for (const Target& x : out)
            if (x.key == key) throw ConfigError("command line", "--target", t, "each target key at most once");
        out.push_back({key, v});
    }
    if (out.empty()) throw ConfigError("command line", "--target", "(none)", "at least one --target key=value");
    return out;
}

std::vector<std::string> params_of(const CalibrationRequest& o, const std::vector<Target>& targets)
{
    std::vector<std::string> p = o.vary;
    if (p.empty())
        for (const Target& t : targets) p.push_back(kDefaultParam.at(t.key));
    for (const std::string& k : p) {
        if (std::find(kParamKeys.begin(), kParamKeys.end(), k) == kParamKeys.end())
            throw ConfigError("command line", "--vary", k, "one of kn, ks, eps_b, mu, c0");
        if (std::count(p.begin(), p.end(), k) > 1)
            throw ConfigError("command line", "--vary", k, "each parameter once");
    }
    return p;
}

double& param_ref(MaterialSpec& m, const std::string& k)
{
    if (k == "kn") return m.kn;
    if (k == "ks") return m.ks;
    if (k == "eps_b") return m.eps_b;
    if (k == "mu") return m.mu;
    return m.c0;
}

//! Sets a parameter; kn carries ks along in proportion (the ratio ks/kn is kept).
void set_param(MaterialSpec& m, const std::string& k, double v)
{
    if (k == "kn" && m.kn > 0) m.ks *= v / m.kn;
    param_ref(m, k) = v;
}

std::string g(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

//! One evaluation: the parameter values, and the mean and sd over seeds of every target.
struct Evaluation {
    std::vector<double> params;
    std::vector<std::vector<double>> values;  //!< per target, per seed
    std::vector<double> mean, sd;
    double objective = 0;
    double worst = 0;  //!< largest relative error
    bool quasi_static = true;
};

class Calibration {
public:
    Calibration(const SceneSpec& spec, const CalibrationRequest& o, const LabProgress& progress)
        : spec_(spec), o_(o), progress_(progress), targets_(parse_targets(o)), params_(params_of(o, targets_)),
          mat_(material_index(spec, spec.lab.material, "lab.material"))
    {
        for (const Target& t : targets_) {
            need_ucs_ = need_ucs_ || t.key == "E" || t.key == "ucs";
            need_biaxial_ = need_biaxial_ || t.key == "phi" || t.key == "c";
        }
    }

    const std::vector<Target>& targets() const { return targets_; }
    const std::vector<std::string>& params() const { return params_; }
    const std::vector<Evaluation>& history() const { return history_; }

    std::vector<double> start() const
    {
        std::vector<double> x;
        MaterialSpec m = spec_.materials[mat_];
        for (const std::string& k : params_) x.push_back(param_ref(m, k));
        return x;
    }

    MaterialSpec material_at(const std::vector<double>& x) const
    {
        MaterialSpec m = spec_.materials[mat_];
        for (std::size_t k = 0; k < params_.size(); ++k) set_param(m, params_[k], x[k]);
        return m;
    }

    const Evaluation& evaluate(const std::vector<double>& x)
    {
        Evaluation ev;
        ev.params = x;
        ev.values.assign(targets_.size(), {});
        SceneSpec s = spec_;
        s.materials[mat_] = material_at(x);
        for (int k = 0; k < seeds(); ++k) {
            s.seed = spec_.seed + k;
            const BulkProperties b = measure_bulk(s, need_ucs_, need_biaxial_, {});
            ev.quasi_static = ev.quasi_static && b.quasi_static;
            for (std::size_t t = 0; t < targets_.size(); ++t) {
                const std::string& key = targets_[t].key;
                ev.values[t].push_back(key == "E"     ? b.young
                                       : key == "ucs" ? b.ucs
                                       : key == "phi" ? b.phi_deg
                                                      : b.cohesion);
            }
        }
        for (std::size_t t = 0; t < targets_.size(); ++t) {
            const SampleStatistics st = describe_sample(ev.values[t]);
            ev.mean.push_back(st.mean);
            ev.sd.push_back(st.sd);
            const double rel = (st.mean - targets_[t].value) / targets_[t].value;
            ev.objective += rel * rel;
            ev.worst = std::max(ev.worst, std::isfinite(rel) ? std::abs(rel) : 1e300);
        }
        if (!std::isfinite(ev.objective)) ev.objective = 1e300;
        history_.push_back(ev);
        report(ev);
        return history_.back();
    }

    const Evaluation& best() const
    {
        return *std::min_element(history_.begin(), history_.end(),
                                 [](const Evaluation& a, const Evaluation& b) { return a.objective < b.objective; });
    }

    int seeds() const { return o_.seeds; }

private:
    void report(const Evaluation& ev) const
    {
        if (!progress_) return;
        std::ostringstream os;
        os << "calibrate #" << history_.size() << ":";
        for (std::size_t k = 0; k < params_.size(); ++k) os << " " << params_[k] << "=" << g(ev.params[k]);
        os << " ->";
        for (std::size_t t = 0; t < targets_.size(); ++t)
            os << " " << targets_[t].key << " " << g(ev.mean[t]) << " +- " << g(ev.sd[t]) << " (target "
               << g(targets_[t].value) << ")";
        os << ", worst error " << g(100 * ev.worst) << "%" << (ev.quasi_static ? "" : ", NOT quasi-static");
        progress_(os.str());
    }

    const SceneSpec& spec_;
    const CalibrationRequest& o_;
    LabProgress progress_;
    std::vector<Target> targets_;
    std::vector<std::string> params_;
    int mat_ = 0;
    bool need_ucs_ = false, need_biaxial_ = false;
    std::vector<Evaluation> history_;
};

bool varies(const Calibration& cal, const std::string& p)
{
    return std::find(cal.params().begin(), cal.params().end(), p) != cal.params().end();
}

//! The scaling step (see calibrate.hpp): kn by E, eps_b by the UCS (net of the kn factor), c0 by c.
std::vector<double> scaled(const Calibration& cal, const Evaluation& ev)
{
    std::vector<double> x = ev.params;
    double kn_factor = 1.0;
    auto index_of = [&](const std::string& target) -> int {
        for (std::size_t t = 0; t < cal.targets().size(); ++t)
            if (cal.targets()[t].key == target) return static_cast<int>(t);
        return -1;
    };
    auto ratio = [&](int t) {
        const double r = cal.targets()[t].value / ev.mean[t];
        return std::isfinite(r) && r > 0 ? std::clamp(r, 0.1, 10.0) : 1.0;
    };
    for (std::size_t k = 0; k < x.size(); ++k) {
        const std::string& p = cal.params()[k];
        if (p == "kn" && index_of("E") >= 0) kn_factor = ratio(index_of("E"));
        if (p == "kn" && index_of("E") >= 0) x[k] *= kn_factor;
    }
    for (std::size_t k = 0; k < x.size(); ++k) {
        const std::string& p = cal.params()[k];
        if (p == "eps_b" && index_of("ucs") >= 0) x[k] *= ratio(index_of("ucs")) / kn_factor;
        if (p == "c0" && index_of("c") >= 0) x[k] *= ratio(index_of("c"));
        // without a UCS target, the bonds' strength sets the cohesion: eps_b follows c
        if (p == "eps_b" && index_of("ucs") < 0 && index_of("c") >= 0 && !varies(cal, "c0"))
            x[k] *= ratio(index_of("c")) / kn_factor;
    }
    return x;
}

json evaluation_json(const Calibration& cal, const Evaluation& ev)
{
    json j;
    for (std::size_t k = 0; k < cal.params().size(); ++k) j["params"][cal.params()[k]] = ev.params[k];
    for (std::size_t t = 0; t < cal.targets().size(); ++t)
        j["achieved"][cal.targets()[t].key] = {{"mean", ev.mean[t]}, {"sd", ev.sd[t]}, {"seeds", ev.values[t]}};
    j["objective"] = ev.objective;
    j["worst_relative_error"] = ev.worst;
    j["quasi_static"] = ev.quasi_static;
    return j;
}

std::string material_toml(const MaterialSpec& m, const std::string& header)
{
    std::ostringstream os;
    os << header << "[[material]]\n"
       << "name = \"" << m.name << "\"\n"
       << "density = " << g(m.density) << "   # kg/m^3\n"
       << "kn = " << g(m.kn) << "   # N/m\n"
       << "ks = " << g(m.ks) << "   # N/m\n"
       << "mu = " << g(m.mu) << "   # dimensionless\n"
       << "c0 = " << g(m.c0) << "   # N at paper resolution (scaled with the radii)\n"
       << "eps_b = " << g(m.eps_b) << "   # dimensionless\n"
       << "bond = \"" << bond_rule_name(m.bond) << "\"\n";
    return os.str();
}

}  // namespace

void check_calibration_request(const SceneSpec& spec, const CalibrationRequest& o)
{
    const std::vector<Target> targets = parse_targets(o);
    const std::vector<std::string> params = params_of(o, targets);
    const MaterialSpec& m = spec.materials[material_index(spec, spec.lab.material, "lab.material")];
    for (const std::string& p : params) {
        MaterialSpec copy = m;
        if (!(param_ref(copy, p) > 0))
            throw ConfigError(spec.source_file, "material " + m.name + "." + p, g(param_ref(copy, p)),
                              "a starting value > 0 for the search (it runs on the logarithm)");
        if (p == "eps_b" && m.bond == BondRule::none)
            throw ConfigError(spec.source_file, "material " + m.name + ".bond", "\"none\"",
                              "a bonded material to vary eps_b (an unbonded material has no bonds to break)");
    }
    if (o.tolerance <= 0 || o.tolerance >= 1)
        throw ConfigError("command line", "--tolerance", g(o.tolerance), "a relative error in (0, 1)");
    if (o.max_evals < 1) throw ConfigError("command line", "--max-evals", std::to_string(o.max_evals), "at least 1");
}

ExitStatus run_calibration(const SceneSpec& spec, const CalibrationRequest& o, RunDirectory& dir,
                           const LabProgress& progress, json& results)
{
    Calibration cal(spec, o, progress);
    const Evaluation first = cal.evaluate(cal.start());
    bool reached = first.worst <= o.tolerance;
    std::string stop = reached ? "targets reached at the starting values" : "";
    if (!reached && o.max_evals > 1) {
        const Evaluation& second = cal.evaluate(scaled(cal, first));
        reached = second.worst <= o.tolerance;
        if (reached) stop = "targets reached after the scaling step";
    }
    if (!reached && static_cast<int>(cal.history().size()) < o.max_evals) {
        const std::vector<double> x0 = cal.best().params;
        const std::size_t n = x0.size();
        nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
        std::vector<double> lx(n), lo(n), hi(n);
        for (std::size_t k = 0; k < n; ++k) {
            lx[k] = std::log(x0[k]);
            lo[k] = lx[k] - std::log(20.0);
            hi[k] = lx[k] + std::log(20.0);
        }
        opt.set_lower_bounds(lo);
        opt.set_upper_bounds(hi);
        opt.set_initial_step(0.2);
        opt.set_maxeval(o.max_evals - static_cast<int>(cal.history().size()));
        opt.set_stopval(o.tolerance * o.tolerance);  // sum of squares below tol^2: every target within tol
        opt.set_xtol_rel(1e-4);
        std::string error;
        auto f = [&](const std::vector<double>& lxk) {
            std::vector<double> x(lxk.size());
            for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::exp(lxk[k]);
            return cal.evaluate(x).objective;
        };
        using F = decltype(f);
        opt.set_min_objective(
            [](const std::vector<double>& x, std::vector<double>&, void* data) { return (*static_cast<F*>(data))(x); },
            &f);
        double value = 0;
        try {
            const nlopt::result r = opt.optimize(lx, value);
            stop = "NLopt LN_NELDERMEAD stopped with code " + std::to_string(static_cast<int>(r));
        } catch (const nlopt::roundoff_limited&) {
            stop = "NLopt: roundoff limited";
        }
        reached = cal.best().worst <= o.tolerance;
    }
    if (stop.empty()) stop = "evaluation budget (--max-evals) spent";

    const Evaluation& best = cal.best();
    const MaterialSpec m = cal.material_at(best.params);
    std::ostringstream head;
    head << "# Calibrated by `stratadem lab calibrate` on scene '" << spec.name << "' at resolution "
         << to_string(spec.lab.resolution) << ", seeds " << spec.seed << ".." << spec.seed + cal.seeds() - 1 << ":\n"
         << "#   " << o.command_line << "\n";
    for (std::size_t t = 0; t < cal.targets().size(); ++t)
        head << "#   " << cal.targets()[t].key << " = " << g(best.mean[t]) << " +- " << g(best.sd[t]) << " "
             << kTargetUnit.at(cal.targets()[t].key) << " (target " << g(cal.targets()[t].value) << ")\n";
    head << "# " << (reached ? "every target within " : "NOT every target within ") << g(100 * o.tolerance)
         << "% (worst " << g(100 * best.worst) << "%). Include it from a scene: include = [\"this-file.toml\"]\n";
    dir.write_file("calibrated.toml", material_toml(m, head.str()));

    results = {{"format", "stratadem-lab-1"},
               {"test", "calibrate"},
               {"scene", spec.name},
               {"resolution", to_string(spec.lab.resolution)},
               {"first_seed", spec.seed},
               {"seeds", cal.seeds()},
               {"tolerance", o.tolerance},
               {"reached", reached},
               {"stop", stop}};
    for (const Target& t : cal.targets()) results["targets"][t.key] = t.value;
    results["vary"] = cal.params();
    for (const Evaluation& ev : cal.history()) results["history"].push_back(evaluation_json(cal, ev));
    results["best"] = evaluation_json(cal, best);
    results["material"] = material_json(m);
    if (progress)
        progress(std::string("calibrate: ") + (reached ? "targets reached" : "targets NOT reached") + " (" + stop +
                 "); best worst error " + g(100 * best.worst) + "%, written to calibrated.toml");
    return reached ? ExitStatus::done : ExitStatus::not_reached;
}

}  // namespace stratadem
