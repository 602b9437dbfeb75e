//! \file scene_keys.cpp  The rows of every scene table (scene_keys.hpp). Units in the rows are the SI units
//! the error messages name; the defaults are those of the spec structs in scene_spec.hpp and lab_spec.hpp.
#include "core/scene/scene_keys.hpp"

#include <cmath>

namespace stratadem {
namespace {

const std::vector<std::string> kCohesionNames{"cap", "spring"};            // CohesionMode order
const std::vector<std::string> kBondNames{"none", "all", "within_layer"};  // BondRule order
const std::vector<std::string> kSourceNames{"pack", "hex", "file"};        // ParticleSource order
const std::vector<std::string> kBondAtNames{"start", "after_settle"};      // BondAt order
const std::vector<std::string> kEstimateNames{"global", "local"};          // StepEstimate order
const std::vector<std::string> kSideNames{"right", "left"};                // hanging-wall side
const std::vector<std::string> kGrowthNames{"none", "weak", "lithified"};  // Growth order
const std::vector<std::string> kPackingNames{"deposit", "hex"};            // LabPacking order
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
//! Most particles a pack, hex block or fault-fold section may hold: far above what a run can use, it
//! catches unit typos (a radius in mm for m) before they exhaust the memory.
constexpr double kMaxParticles = 1e8;
const std::string kRequired = "**required**";

template <class S> using Check = std::function<void(const Tab&, const S&, const SceneSpec&)>;
using Literal = std::optional<std::string>;

//! `k` with `check` run right after its read.
template <class S> SceneKey<S> then(SceneKey<S> k, Check<S> check)
{
    auto read = k.read;
    k.read = [read, check](const Tab& t, S& s, const SceneSpec& scene) {
        read(t, s, scene);
        check(t, s, scene);
    };
    return k;
}

//! A number within `b`, in `unit`; `required`: no default.
template <class S> SceneKey<S> real(const char* name, double S::*m, Bound b, const std::string& unit,
                                    bool required = false)
{
    const std::optional<double> d = required ? std::nullopt : std::optional<double>(S{}.*m);
    return {name, "number", unit, d ? num(*d) : kRequired,
            [=](const Tab& t, S& s, const SceneSpec&) { s.*m = t.number(name, d, b, unit); },
            [=](const S& s, const SceneSpec&) -> Literal { return num(s.*m); }};
}

//! An integer >= min (and <= max); `required`: no default.
template <class S, class T> SceneKey<S> whole(const char* name, T S::*m, std::int64_t min, bool required = false,
                                              std::int64_t max = kTomlIntMax)
{
    const std::optional<std::int64_t> d = required ? std::nullopt : std::optional<std::int64_t>(S{}.*m);
    return {name, "integer", "", d ? std::to_string(*d) : kRequired,
            [=](const Tab& t, S& s, const SceneSpec&) { s.*m = T(t.integer(name, d, min, max)); },
            [=](const S& s, const SceneSpec&) -> Literal { return std::to_string(std::int64_t(s.*m)); }};
}

//! A string; `required`: no default and not empty.
template <class S> SceneKey<S> text(const char* name, std::string S::*m, bool required)
{
    const std::optional<std::string> d = required ? std::nullopt : std::optional<std::string>(S{}.*m);
    return {name, "string", "", d ? str(*d) : kRequired,
            [=](const Tab& t, S& s, const SceneSpec&) { s.*m = t.text(name, d); },
            [=](const S& s, const SceneSpec&) -> Literal { return str(s.*m); }};
}

//! The name of one of the scene's `what` (e.g. "[[material]]", listed by `names`); "" allowed unless required.
template <class S>
SceneKey<S> reference(const char* name, std::string S::*m, bool required, const std::string& what,
                      std::function<std::vector<std::string>(const SceneSpec&)> names)
{
    return then<S>(text<S>(name, m, required), [=](const Tab& t, const S& s, const SceneSpec& scene) {
        if (required || !(s.*m).empty()) require_name(t, name, s.*m, names(scene), what);
    });
}

std::vector<std::string> material_names(const SceneSpec& s)
{
    return names_of(s.materials);
}
std::vector<std::string> body_names(const SceneSpec& s)
{
    return names_of(s.bodies);
}

//! One of `names`, stored as the enum E of the same order; `required`: no default.
template <class S, class E>
SceneKey<S> choice(const char* name, E S::*m, const std::vector<std::string>& names, bool required = false)
{
    const std::optional<std::size_t> d = required ? std::nullopt : std::optional<std::size_t>(std::size_t(S{}.*m));
    return {name, "string", "", d ? str(names[*d]) : kRequired,
            [=, &names](const Tab& t, S& s, const SceneSpec&) { s.*m = E(t.choice(name, d, names)); },
            [=, &names](const S& s, const SceneSpec&) -> Literal { return str(names[std::size_t(s.*m)]); }};
}

template <class S> SceneKey<S> flag(const char* name, bool S::*m)
{
    const bool d = S{}.*m;
    return {name, "boolean", "", d ? "true" : "false",
            [=](const Tab& t, S& s, const SceneSpec&) { s.*m = t.flag(name, d); },
            [=](const S& s, const SceneSpec&) -> Literal { return std::string(s.*m ? "true" : "false"); }};
}

//! An [x, y] pair; `what` names its parts and unit ("[x, y] (m)"); `required`: no default.
template <class S> SceneKey<S> pair(const char* name, Vec2 S::*m, const std::string& what, bool required = false)
{
    const std::optional<Vec2> d = required ? std::nullopt : std::optional<Vec2>(S{}.*m);
    const std::string parts = what.substr(0, what.find(']') + 1);  // "[x, y]"
    return {name, "array `" + parts + "`", what.substr(what.find('(') + 1, what.find(')') - what.find('(') - 1),
            d ? vec({d->x, d->y}) : kRequired,
            [=](const Tab& t, S& s, const SceneSpec&) { s.*m = t.vec2(name, d, what); },
            [=](const S& s, const SceneSpec&) -> Literal { return vec({(s.*m).x, (s.*m).y}); }};
}

//! A required box [x0, y0, x1, y1] in m, with x1 > x0 and y1 > y0.
template <class S> SceneKey<S> box(const char* name, double S::*x0, double S::*y0, double S::*x1, double S::*y1)
{
    return {name, "array `[x0, y0, x1, y1]`", "m", kRequired,
            [=](const Tab& t, S& s, const SceneSpec&) { t.box(name, s.*x0, s.*y0, s.*x1, s.*y1); },
            [=](const S& s, const SceneSpec&) -> Literal { return vec({s.*x0, s.*y0, s.*x1, s.*y1}); }};
}

}  // namespace

// ---- the tables ---------------------------------------------------------------------------------------------

template <> const std::vector<SceneKey<SceneSpec>>& scene_keys()
{
    using S = SceneSpec;
    static const std::vector<SceneKey<S>> rows{
        then<S>(text<S>("name", &S::name, true),
                [](const Tab& t, const S& s, const SceneSpec&) {
                    // the name becomes the default run directory runs/<name>-seed<seed>: a plain file name
                    const bool plain = s.name.find_first_of("/\\") == std::string::npos && s.name[0] != '.' &&
                                       std::none_of(s.name.begin(), s.name.end(),
                                                    [](unsigned char c) { return c < 32; });
                    if (!plain)
                        t.fail("name",
                               "a plain file name (no '/', '\\' or control characters, not starting with '.')");
                }),
        {"seed", "integer", "", "1",
         [](const Tab& t, S& s, const SceneSpec&) { s.seed = std::uint64_t(t.integer("seed", 1, 0, kInt64Max)); },
         [](const S& s, const SceneSpec&) -> Literal { return std::to_string(std::int64_t(s.seed)); }},
        pair<S>("gravity", &S::gravity, "[gx, gy] (m/s^2)"),
        real<S>("damping", &S::damping, Bound::non_negative, "1/s"),  // drag alpha
        choice<S>("cohesion", &S::cohesion, kCohesionNames),          // where C0 sits
    };
    return rows;
}

template <> const std::vector<SceneKey<MaterialSpec>>& scene_keys()
{
    using S = MaterialSpec;
    static const std::vector<SceneKey<S>> rows{
        text<S>("name", &S::name, true),  // unique: checked by the reader
        real<S>("density", &S::density, Bound::positive, "kg/m^3"),
        real<S>("kn", &S::kn, Bound::positive, "N/m"),
        real<S>("ks", &S::ks, Bound::non_negative, "N/m"),
        real<S>("mu", &S::mu, Bound::non_negative, "dimensionless"),
        real<S>("c0", &S::c0, Bound::non_negative, "N"),
        real<S>("eps_b", &S::eps_b, Bound::positive, "dimensionless"),
        choice<S>("bond", &S::bond, kBondNames),
    };
    return rows;
}

template <> const std::vector<SceneKey<PairRuleSpec>>& scene_keys()
{
    using S = PairRuleSpec;
    const auto material = [](const SceneSpec& scene, const std::string& name) -> const MaterialSpec& {
        return *std::find_if(scene.materials.begin(), scene.materials.end(),
                             [&](const MaterialSpec& m) { return m.name == name; });
    };
    static const std::vector<SceneKey<S>> rows{
        reference<S>("a", &S::a, true, "[[material]]", material_names),
        then<S>(reference<S>("b", &S::b, true, "[[material]]", material_names),
                [](const Tab& t, const S& p, const SceneSpec&) {
                    if (p.a == p.b) t.fail("b", "a material other than a = " + str(p.a));
                }),
        {"kn", "number", "N/m", "the smaller `kn` of `a` and `b`",
         [material](const Tab& t, S& p, const SceneSpec& scene) {
             const double softer = std::min(material(scene, p.a).kn, material(scene, p.b).kn);
             p.kn = t.number("kn", softer, Bound::positive, "N/m");
         },
         [](const S& p, const SceneSpec&) -> Literal { return num(p.kn); }},
        real<S>("ks", &S::ks, Bound::non_negative, "N/m"),
        real<S>("mu", &S::mu, Bound::non_negative, "dimensionless"),
        real<S>("c0", &S::c0, Bound::non_negative, "N"),
        real<S>("eps_b", &S::eps_b, Bound::positive, "dimensionless"),
        flag<S>("bond", &S::bond),
        then<S>(flag<S>("within_layer", &S::within_layer),
                [](const Tab& t, const S& p, const SceneSpec&) {
                    if (p.within_layer && !p.bond) t.fail("within_layer", "false unless bond = true");
                }),
    };
    return rows;
}

template <> const std::vector<SceneKey<ParticlesSpec>>& scene_keys()
{
    using S = ParticlesSpec;
    static const std::vector<SceneKey<S>> rows{
        then<S>(choice<S>("source", &S::source, kSourceNames, true),
                [](const Tab& t, const S& p, const SceneSpec&) {
                    // exactly the sub-table of the chosen source
                    const std::string& chosen = kSourceNames[std::size_t(p.source)];
                    const std::string because = " because particles.source = " + str(chosen);
                    if (!t.has(chosen)) t.fail(chosen, "a table [particles." + chosen + "]" + because);
                    for (const std::string& name : kSourceNames)
                        if (name != chosen && t.has(name)) t.fail(name, "no table [particles." + name + "]" + because);
                }),
    };
    return rows;
}

const std::string& particle_source_name(ParticleSource s)
{
    return kSourceNames[std::size_t(s)];
}

template <> const std::vector<SceneKey<PackSpec>>& scene_keys()
{
    using S = PackSpec;
    static const std::vector<SceneKey<S>> rows{
        box<S>("box", &S::x0, &S::y0, &S::x1, &S::y1),
        real<S>("radius_min", &S::radius_min, Bound::positive, "m", true),
        then<S>(real<S>("radius_max", &S::radius_max, Bound::positive, "m", true),
                [](const Tab& t, const S& k, const SceneSpec&) {
                    if (k.radius_min > k.radius_max) t.fail("radius_min", "at most radius_max = " + num(k.radius_max));
                    if (k.x1 - k.x0 < 2 * k.radius_max)
                        t.fail("box", "a box at least 2 * radius_max = " + num(2 * k.radius_max) + " m wide");
                    const double most = (k.x1 - k.x0) * (k.y1 - k.y0) / (M_PI * k.radius_min * k.radius_min);
                    if (most > kMaxParticles)
                        t.fail("radius_min", "a radius that gives at most " + num(kMaxParticles) +
                                                 " particles in the box (up to " + num(std::round(most)) + " here)");
                }),
        whole<S>("radius_classes", &S::radius_classes, 0),  // 0 = continuous
        real<S>("layer_thickness", &S::layer_thickness, Bound::non_negative, "m"),
        reference<S>("material", &S::material, true, "[[material]]", material_names),
    };
    return rows;
}

template <> const std::vector<SceneKey<HexSpec>>& scene_keys()
{
    using S = HexSpec;
    static const std::vector<SceneKey<S>> rows{
        whole<S>("rows", &S::rows, 1, true),
        then<S>(whole<S>("cols", &S::cols, 1, true),
                [](const Tab& t, const S& k, const SceneSpec&) {
                    if (double(k.rows) * k.cols > kMaxParticles)
                        t.fail("cols", "rows * cols at most " + num(kMaxParticles) + " particles");
                }),
        real<S>("radius", &S::radius, Bound::positive, "m", true),
        pair<S>("origin", &S::origin, "[x, y] (m)"),  // first disc centre
        reference<S>("material", &S::material, true, "[[material]]", material_names),
    };
    return rows;
}

template <> const std::vector<SceneKey<FileSpec>>& scene_keys()
{
    using S = FileSpec;
    static const std::vector<SceneKey<S>> rows{
        {"path", "string", "", kRequired,
         [](const Tab& t, S& f, const SceneSpec&) {  // a CSV file, relative to the scene file's folder
             f.path = resolve_file(t.file(), t.key("path"), t.get("path"), t.text("path", {}), "file");
         },
         [](const S& f, const SceneSpec&) -> Literal { return str(f.path); }},
        reference<S>("material", &S::material, false, "[[material]]", material_names),  // rows without one
    };
    return rows;
}

template <> const std::vector<SceneKey<BodySpec>>& scene_keys()
{
    using S = BodySpec;
    static const std::vector<SceneKey<S>> rows{
        text<S>("name", &S::name, true),  // unique: checked by the reader
        pair<S>("velocity", &S::velocity, "[vx, vy] (m/s)"),
    };
    return rows;
}

template <> const std::vector<SceneKey<WallSpec>>& scene_keys()
{
    using S = WallSpec;
    static const std::vector<SceneKey<S>> rows{
        text<S>("name", &S::name, true),  // unique: checked by the reader
        pair<S>("from", &S::from, "[x, y] (m)", true),
        then<S>(pair<S>("to", &S::to, "[x, y] (m)", true),
                [](const Tab& t, const S& w, const SceneSpec&) {
                    if (w.from.x == w.to.x && w.from.y == w.to.y)
                        t.fail("to", "a point other than from = " + vec({w.from.x, w.from.y}));
                }),
        real<S>("kn", &S::kn, Bound::non_negative, "N/m"),  // 0 = the stiffest rule's kn
        reference<S>("body", &S::body, false, "[[body]]", body_names),  // "" = fixed
    };
    return rows;
}

template <> const std::vector<SceneKey<KinematicSpec>>& scene_keys()
{
    using S = KinematicSpec;
    static const std::vector<SceneKey<S>> rows{
        reference<S>("body", &S::body, true, "[[body]]", body_names),
        box<S>("box", &S::x0, &S::y0, &S::x1, &S::y1),  // selection box
    };
    return rows;
}

template <> const std::vector<SceneKey<TimeSpec>>& scene_keys()
{
    using S = TimeSpec;
    static const std::vector<SceneKey<S>> rows{
        {"dt", "number or `\"auto\"`", "s", str("auto"),
         [](const Tab& t, S& s, const SceneSpec&) {
             const toml::node* dt = t.get("dt");
             s.dt_auto = !dt || (dt->is_string() && dt->as_string()->get() == "auto");
             if (!s.dt_auto) s.dt = t.number("dt", {}, Bound::positive, "s", " or \"auto\"");
         },
         [](const S& s, const SceneSpec&) -> Literal { return s.dt_auto ? str("auto") : num(s.dt); }},
        real<S>("safety", &S::safety, Bound::fraction, "dimensionless"),  // of the critical step
        whole<S>("min_coordination", &S::min_coordination, 1),          // contacts
        [] {
            auto k = choice<S>("estimate", &S::estimate, kEstimateNames);
            // written only when not the default: resolved configs (and so the checkpoints of runs made before
            // the key existed, which resume only under the same text) stay as they were for "global"
            k.write = [](const S& s, const SceneSpec&) -> Literal {
                if (s.estimate == StepEstimate::global) return std::nullopt;
                return str(kEstimateNames[std::size_t(s.estimate)]);
            };
            return k;
        }(),
    };
    return rows;
}

template <> const std::vector<SceneKey<StagesSpec>>& scene_keys()
{
    using S = StagesSpec;
    static const std::vector<SceneKey<S>> rows{
        real<S>("settle_time", &S::settle_time, Bound::non_negative, "s"),
        real<S>("settle_max_speed", &S::settle_max_speed, Bound::non_negative, "m/s"),
        then<S>(choice<S>("bond_at", &S::bond_at, kBondAtNames),
                [](const Tab& t, const S& s, const SceneSpec&) {
                    if (s.bond_at == BondAt::after_settle && s.settle_time == 0)
                        t.fail("bond_at", "\"start\" when stages.settle_time = 0 (there is no settling stage)");
                }),
        real<S>("bond_tolerance", &S::bond_tolerance, Bound::non_negative, "m"),
        real<S>("run_time", &S::run_time, Bound::non_negative, "s"),
    };
    return rows;
}

template <> const std::vector<SceneKey<NeighbourSpec>>& scene_keys()
{
    using S = NeighbourSpec;
    static const std::vector<SceneKey<S>> rows{
        real<S>("skin", &S::skin, Bound::non_negative, "m"),  // 0 = auto
        whole<S>("reorder_every", &S::reorder_every, 0),      // rebuilds
    };
    return rows;
}

template <> const std::vector<SceneKey<GuardSpec>>& scene_keys()
{
    using S = GuardSpec;
    static const std::vector<SceneKey<S>> rows{
        real<S>("max_speed", &S::max_speed, Bound::positive, "m/s"),
        whole<S>("check_every", &S::check_every, 1),  // steps
        {"domain", "`\"none\"` or array `[x0, y0, x1, y1]`", "m", str("none"),
         [](const Tab& u, S& g, const SceneSpec&) {
             const toml::node* dom = u.get("domain");
             if (dom && dom->is_string() && dom->as_string()->get() != "none")
                 u.fail("domain", "\"none\" or a box [x0, y0, x1, y1] (m) with x1 > x0 and y1 > y0");
             if (dom && !dom->is_string()) u.box("domain", g.domain_x0, g.domain_y0, g.domain_x1, g.domain_y1);
         },
         [](const S& g, const SceneSpec&) -> Literal {
             return g.domain_x1 > g.domain_x0 ? vec({g.domain_x0, g.domain_y0, g.domain_x1, g.domain_y1})
                                              : str("none");
         }},
    };
    return rows;
}

//! A restart-checkpoint interval that only fault-fold scenes (`fault_fold`) or only other scenes have.
SceneKey<OutputSpec> checkpoint_every(const char* name, double OutputSpec::*m, const std::string& unit,
                                      bool fault_fold, const std::string& refusal)
{
    auto k = real<OutputSpec>(name, m, Bound::non_negative, unit);
    auto read = k.read;
    k.read = [=](const Tab& t, OutputSpec& o, const SceneSpec& scene) {
        if (scene.fault_fold.enabled != fault_fold && t.has(name)) t.fail(name, refusal);
        read(t, o, scene);
    };
    auto write = k.write;
    k.write = [=](const OutputSpec& o, const SceneSpec& scene) -> Literal {
        return scene.fault_fold.enabled == fault_fold ? write(o, scene) : std::nullopt;
    };
    return k;
}

template <> const std::vector<SceneKey<OutputSpec>>& scene_keys()
{
    using S = OutputSpec;
    static const std::vector<SceneKey<S>> rows{
        real<S>("snapshot_every", &S::snapshot_every, Bound::non_negative, "s"),  // s of model time
        real<S>("progress_every", &S::progress_every, Bound::non_negative, "s"),  // s of wall time
        [] {
            auto k = whole<S>("thermo_every", &S::thermo_every, 0);  // steps, 0 = none
            // written only when not the default, so the resolved configs of runs made before the key are unchanged
            k.write = [](const S& o, const SceneSpec&) -> Literal {
                if (o.thermo_every == S{}.thermo_every) return std::nullopt;
                return std::to_string(o.thermo_every);
            };
            return k;
        }(),
        // restart checkpoints: by slip in a fault-fold scene, by model time in any other
        checkpoint_every("checkpoint_every_slip", &S::checkpoint_every_slip, "m of slip", true,
                         "a key of [fault_fold] scenes only (use output.checkpoint_every_time, s of model time)"),
        checkpoint_every("checkpoint_every_time", &S::checkpoint_every_time, "s of model time", false,
                         "no such key in a [fault_fold] scene (use output.checkpoint_every_slip, m of slip)"),
        real<S>("checkpoint_every_wall", &S::checkpoint_every_wall, Bound::non_negative, "s of wall time"),
    };
    return rows;
}

template <> const std::vector<SceneKey<FaultFoldSpec>>& scene_keys()
{
    using S = FaultFoldSpec;
    static const std::vector<SceneKey<S>> rows{
        choice<S>("resolution", &S::resolution, resolution_names()),  // radii x1, x2, x4
        real<S>("width", &S::width, Bound::positive, "m"),            // section width
        real<S>("height", &S::height, Bound::positive, "m"),          // cover thickness
        then<S>(real<S>("dip", &S::dip, Bound::positive, "degrees"),
                [](const Tab& t, const S& f, const SceneSpec&) {
                    if (f.dip >= 90) t.fail("dip", "a dip in (0, 90) degrees");
                }),
        {"tip_x", "number", "m", "`width / 2`",  // fault tip, m from the left; the default follows the width
         [](const Tab& t, S& f, const SceneSpec&) {
             f.tip_x = t.number("tip_x", f.width / 2, Bound::positive, "m");
             if (f.tip_x >= f.width)
                 t.fail("tip_x", "a position inside the section (< width = " + num(f.width) + " m)");
         },
         [](const S& f, const SceneSpec&) -> Literal { return num(f.tip_x); }},
        {"hanging_wall", "string", "", str(kSideNames[0]),
         [](const Tab& t, S& f, const SceneSpec&) { f.hanging_wall_right = t.choice("hanging_wall", 0, kSideNames) == 0; },
         [](const S& f, const SceneSpec&) -> Literal { return str(kSideNames[f.hanging_wall_right ? 0 : 1]); }},
        real<S>("slip", &S::slip, Bound::positive, "m"),             // total fault slip
        real<S>("slip_rate", &S::slip_rate, Bound::positive, "m/s"),  // m/s of model time
        real<S>("radius_min", &S::radius_min, Bound::positive, "m at paper resolution"),
        then<S>(real<S>("radius_max", &S::radius_max, Bound::positive, "m at paper resolution"),
                [](const Tab& t, const S& f, const SceneSpec&) {
                    if (f.radius_min > f.radius_max) t.fail("radius_min", "at most radius_max = " + num(f.radius_max));
                    const double most = f.width * f.height / (M_PI * std::pow(f.scale() * f.radius_min, 2));
                    if (most > kMaxParticles)
                        t.fail("width", "a section of at most " + num(kMaxParticles) + " particles (up to " +
                                            num(std::round(most)) +
                                            " here, width * height / (pi * r_min^2) at this resolution)");
                    // the basement rows reach past the section by the slip (build_fault_fold): refuse before
                    // allocating
                    if (f.slip > 10 * f.width)
                        t.fail("slip", "at most 10 x width = " + num(10 * f.width) +
                                           " m (a larger slip carries the hanging wall far out of the section)");
                    const double basement =
                        (f.width + 2 * f.slip + 12 * f.scale() * f.radius_max) / (2 * f.scale() * f.radius_min);
                    if (basement > kMaxParticles)
                        t.fail("slip", "a basement of at most " + num(kMaxParticles) + " discs (about " +
                                           num(std::round(basement)) +
                                           " here, (width + 2 slip) / (2 r_min) at this resolution)");
                }),
        whole<S>("radius_classes", &S::radius_classes, 0),  // 0 = continuous
        real<S>("layer_thickness", &S::layer_thickness, Bound::positive, "m at paper resolution"),
        reference<S>("cover", &S::cover, true, "[[material]]", material_names),  // pregrowth material
        choice<S>("growth", &S::growth, kGrowthNames),
        then<S>(text<S>("growth_material", &S::growth_material, false),
                [](const Tab& t, const S& f, const SceneSpec& scene) {
                    if (f.growth != Growth::weak) return;
                    if (f.growth_material.empty()) t.fail("growth_material", "a [[material]] name when growth = \"weak\"");
                    require_name(t, "growth_material", f.growth_material, material_names(scene), "[[material]]");
                }),
        real<S>("growth_interval", &S::growth_interval, Bound::positive, "m of slip"),
        real<S>("sea_level_offset", &S::sea_level_offset, Bound::finite, "m"),  // above the top
        real<S>("early_late_slip", &S::early_late_slip, Bound::non_negative, "m of slip"),
        real<S>("bond_tolerance", &S::bond_tolerance, Bound::non_negative, "m at paper resolution"),
        flag<S>("merge_top_sliver", &S::merge_top_sliver),                     // thin top layer joins the next
        real<S>("grip_eps_b", &S::grip_eps_b, Bound::positive, "dimensionless"),  // basement grip
        real<S>("settle_time", &S::settle_time, Bound::non_negative, "s"),        // s of model time
        real<S>("settle_max_speed", &S::settle_max_speed, Bound::non_negative, "m/s"),
        real<S>("deposit_settle_time", &S::deposit_settle_time, Bound::non_negative, "s"),
        real<S>("deposit_settle_speed", &S::deposit_settle_speed, Bound::non_negative, "m/s"),
        real<S>("snapshot_every", &S::snapshot_every, Bound::positive, "m of slip"),
        real<S>("frame_every", &S::frame_every, Bound::positive, "m of slip"),
    };
    return rows;
}

template <> const std::vector<SceneKey<LabSpec>>& scene_keys()
{
    using S = LabSpec;
    static const std::vector<SceneKey<S>> rows{
        reference<S>("material", &S::material, true, "[[material]]", material_names),  // under test
        choice<S>("resolution", &S::resolution, resolution_names()),                     // radii x1, x2, x4
        real<S>("radius_min", &S::radius_min, Bound::positive, "m at paper resolution"),
        then<S>(real<S>("radius_max", &S::radius_max, Bound::positive, "m at paper resolution"),
                [](const Tab& t, const S& l, const SceneSpec&) {
                    if (l.radius_min > l.radius_max) t.fail("radius_min", "at most radius_max = " + num(l.radius_max));
                }),
        whole<S>("radius_classes", &S::radius_classes, 0),  // 0 = continuous
        choice<S>("packing", &S::packing, kPackingNames),   // sample generator
        real<S>("bond_tolerance", &S::bond_tolerance, Bound::non_negative, "m at paper resolution"),
        real<S>("preload", &S::preload, Bound::non_negative, "Pa"),
        real<S>("relax_time", &S::relax_time, Bound::non_negative, "s of model time"),
        then<S>(real<S>("width_diameters", &S::width_diameters, Bound::positive, "mean element diameters"),
                [](const Tab& t, const S& l, const SceneSpec&) {
                    if (l.width_diameters < 15) t.fail("width_diameters", "at least 15 mean element diameters");
                }),
        then<S>(real<S>("aspect", &S::aspect, Bound::positive, "height / width, dimensionless"),
                [](const Tab& t, const S& l, const SceneSpec&) {
                    if (l.width_diameters * l.width_diameters * l.aspect > kMaxParticles)  // the sample's elements
                        t.fail("width_diameters", "a sample of at most " + num(kMaxParticles) +
                                                      " elements (width_diameters^2 * aspect = " +
                                                      num(l.width_diameters * l.width_diameters * l.aspect) + " here)");
                }),
        then<S>(real<S>("strain_per_step", &S::strain_per_step, Bound::positive, "strain per time step"),
                [](const Tab& t, const S& l, const SceneSpec&) {
                    if (l.strain_per_step > 1e-5)
                        t.fail("strain_per_step", "at most 1e-5 per step (quasi-static loading)");
                }),
        whole<S>("ramp_steps", &S::ramp_steps, 0),  // time steps
        real<S>("max_strain", &S::max_strain, Bound::fraction, "axial strain, dimensionless"),
        real<S>("stop_fraction", &S::stop_fraction, Bound::fraction, "of the peak stress"),
        {"confining", "array of numbers", "Pa", [] {
             std::vector<std::string> d;
             for (double c : S{}.confining) d.push_back(num(c));
             return "[" + join(d) + "]";
         }(),
         [](const Tab& t, S& l, const SceneSpec&) {  // biaxial sigma_3 values
             l.confining = t.number_list("confining", S{}.confining, 1, Bound::non_negative, "Pa");
         },
         [](const S& l, const SceneSpec&) -> Literal {
             std::vector<std::string> sig;
             for (double c : l.confining) sig.push_back(num(c));
             return "[" + join(sig) + "]";
         }},
        real<S>("servo_gain", &S::servo_gain, Bound::fraction, "of the stress error per step"),
        real<S>("ke_ratio_max", &S::ke_ratio_max, Bound::positive, "kinetic / elastic energy"),
        whole<S>("record_every", &S::record_every, 1),  // time steps
        real<S>("repose_width_diameters", &S::repose_width_diameters, Bound::positive, "mean element diameters"),
        then<S>(real<S>("repose_aspect", &S::repose_aspect, Bound::positive, "height / width, dimensionless"),
                [](const Tab& t, const S& l, const SceneSpec&) {
                    const double column = l.repose_width_diameters * l.repose_width_diameters * l.repose_aspect;
                    if (column > kMaxParticles)
                        t.fail("repose_width_diameters",
                               "a column of at most " + num(kMaxParticles) +
                                   " elements (repose_width_diameters^2 * repose_aspect = " + num(column) + " here)");
                }),
        real<S>("repose_time", &S::repose_time, Bound::positive, "s of model time"),
        real<S>("repose_max_speed", &S::repose_max_speed, Bound::positive, "m/s"),
    };
    return rows;
}

// ---- the rows as docs/scenes.md lists them ---------------------------------------------------------------

namespace {
template <class S> void add_docs(std::vector<SceneKeyDoc>& out, const std::string& table)
{
    for (const SceneKey<S>& k : scene_keys<S>()) out.push_back({table, k.name, k.type, k.default_text});
}
}  // namespace

std::vector<SceneKeyDoc> scene_key_docs()
{
    std::vector<SceneKeyDoc> out;
    add_docs<SceneSpec>(out, "[scene]");
    add_docs<MaterialSpec>(out, "[[material]]");
    add_docs<PairRuleSpec>(out, "[[pair_rule]]");
    add_docs<ParticlesSpec>(out, "[particles]");
    add_docs<PackSpec>(out, "[particles.pack]");
    add_docs<HexSpec>(out, "[particles.hex]");
    add_docs<FileSpec>(out, "[particles.file]");
    add_docs<BodySpec>(out, "[[body]]");
    add_docs<WallSpec>(out, "[[wall]]");
    add_docs<KinematicSpec>(out, "[[kinematic]]");
    add_docs<TimeSpec>(out, "[time]");
    add_docs<StagesSpec>(out, "[stages]");
    add_docs<NeighbourSpec>(out, "[neighbour]");
    add_docs<GuardSpec>(out, "[guard]");
    add_docs<OutputSpec>(out, "[output]");
    add_docs<FaultFoldSpec>(out, "[fault_fold]");
    add_docs<LabSpec>(out, "[lab]");
    return out;
}

}  // namespace stratadem
