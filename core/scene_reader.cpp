//! \file scene_reader.cpp  Scene TOML reader: overrides, validation, defaults, and the TOML writer.
#include "scene_reader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kCohesionNames{"cap", "spring"};            // CohesionMode order
const std::vector<std::string> kBondNames{"none", "all", "within_layer"};  // BondRule order
const std::vector<std::string> kSourceNames{"pack", "hex", "file"};        // ParticleSource order
const std::vector<std::string> kBondAtNames{"start", "after_settle"};      // BondAt order
const std::vector<std::string> kEstimateNames{"global", "local"};          // StepEstimate order
const std::vector<std::string> kSideNames{"right", "left"};                // hanging-wall side
const std::vector<std::string> kGrowthNames{"none", "weak", "lithified"};  // Growth order
const std::vector<std::string> kPackingNames{"deposit", "hex"};            // LabPacking order
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
//! Most particles a pack, hex block or fault-fold section may hold: far above what a run can use, it
//! catches unit typos (a radius in mm for m) before they exhaust the memory.
constexpr double kMaxParticles = 1e8;

// ---- literals: used both in error messages and by to_toml ------------------------------------------

//! `v` with the fewest significant digits from `first` on that read back exactly.
std::string exact(double v, int first)
{
    char buf[40];
    for (int digits = first; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

//! Short decimal text that reads back to exactly `v` ("1e+09", "2600.0", "0.35"), a TOML float literal.
std::string num(double v)
{
    const std::string with_exponent = exact(v, 1), plain = exact(v, 15);  // plain: no exponent below 1e15
    std::string s = with_exponent.size() < plain.size() ? with_exponent : plain;
    if (s.find_first_of(".en") == std::string::npos) s += ".0";  // "2" -> "2.0"; "1e+09", "inf" stay
    return s;
}

//! A TOML basic string.
std::string str(const std::string& s)
{
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
        } else if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += char(c);
        }
    }
    return out + "\"";
}

std::string vec(std::initializer_list<double> xs)
{
    std::string out = "[";
    for (double x : xs) out += (out.size() > 1 ? ", " : "") + num(x);
    return out + "]";
}

std::string join(const std::vector<std::string>& xs, const std::string& sep = ", ")
{
    std::string out;
    for (const auto& x : xs) out += (out.empty() ? "" : sep) + x;
    return out;
}

//! One-line text of a TOML value for error messages (long ones cut at 80 characters).
std::string show(const toml::node& n)
{
    std::vector<std::string> items;
    std::string s;
    if (auto v = n.as_string())
        s = str(v->get());
    else if (auto v = n.as_floating_point())
        s = num(v->get());
    else if (auto v = n.as_integer())
        s = std::to_string(v->get());
    else if (auto v = n.as_boolean())
        s = v->get() ? "true" : "false";
    else if (auto a = n.as_array()) {
        for (auto&& e : *a) items.push_back(show(e));
        s = "[" + join(items) + "]";
    } else if (auto t = n.as_table()) {
        for (auto&& [k, e] : *t) items.push_back(std::string(k.str()) + " = " + show(e));
        s = "{" + join(items) + "}";
    } else {
        std::ostringstream os;  // dates and times
        n.visit([&](auto&& x) { os << x; });
        s = os.str();
    }
    return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

//! "file:line" when the node was read from `file`, else "file" (defaults, --set values).
std::string where(const std::string& file, const toml::node* n)
{
    if (n && n->source().path && *n->source().path == file && n->source().begin.line > 0)
        return file + ":" + std::to_string(n->source().begin.line);
    return file;
}

[[noreturn]] void fail_at(const std::string& file, const std::string& key, const toml::node* n,
                          const std::string& expected)
{
    throw ConfigError(where(file, n), key, n ? show(*n) : "(missing)", expected);
}

// ---- typed, range-checked access to one TOML table ----------------------------------------------------

//! What a number must satisfy; kBoundText says it in words.
enum class Bound { finite, non_negative, positive, fraction };
const char* const kBoundText[] = {"a finite number", "a number >= 0", "a number > 0", "a number in (0, 1]"};

//! A TOML table (possibly absent: every key then reads as missing) with its dotted path for messages.
class Tab {
public:
    Tab(const std::string& file, std::string path, const toml::table* t) : file_(file), path_(std::move(path)), t_(t) {}

    std::string key(std::string_view k) const { return path_.empty() ? std::string(k) : path_ + "." + std::string(k); }
    const toml::node* get(std::string_view k) const { return t_ ? t_->get(k) : nullptr; }
    bool has(std::string_view k) const { return get(k) != nullptr; }

    [[noreturn]] void fail(std::string_view k, const std::string& expected) const
    {
        const toml::node* n = get(k);
        if (n) fail_at(file_, key(k), n, expected);
        throw ConfigError(where(file_, path_.empty() ? nullptr : t_), key(k), "(missing)", expected);
    }

    //! Refuses any key not in `keys`; `here` says where they are allowed ("here", "in an included file").
    void allow(const std::vector<std::string>& keys, const std::string& here = "here") const
    {
        if (!t_) return;
        for (auto&& [k, n] : *t_)
            if (std::find(keys.begin(), keys.end(), k.str()) == keys.end())
                fail_at(file_, key(k.str()), &n, "a known key (allowed " + here + ": " + join(keys) + ")");
    }

    //! A number (an integer is accepted) within `b`; `unit` names its SI unit; no default = required.
    double number(std::string_view k, std::optional<double> def, Bound b, const std::string& unit,
                  const std::string& alt = "") const
    {
        const std::string expected = kBoundText[int(b)] + (" (" + unit + ")") + alt;
        const toml::node* n = get(k);
        if (!n) return def ? *def : required<double>(k, expected);
        double v = 0;
        if (auto i = n->as_integer())
            v = double(i->get());
        else if (auto f = n->as_floating_point())
            v = f->get();
        else
            fail(k, expected);
        const bool ok =
            std::isfinite(v) && (b == Bound::finite || (b == Bound::non_negative && v >= 0) ||
                                 (b == Bound::positive && v > 0) || (b == Bound::fraction && v > 0 && v <= 1));
        if (!ok) fail(k, expected);
        return v;
    }

    //! An integer in [min, max]; no default = required.
    std::int64_t integer(std::string_view k, std::optional<std::int64_t> def, std::int64_t min,
                         std::int64_t max = kIntMax) const
    {
        const toml::node* n = get(k);
        const std::string expected = "an integer >= " + std::to_string(min);
        if (!n) return def ? *def : required<std::int64_t>(k, expected);
        auto i = n->as_integer();
        if (!i || i->get() < min) fail(k, expected);
        if (i->get() > max) fail(k, expected + " and <= " + std::to_string(max));
        return i->get();
    }

    //! A string; with no default the key is required and must not be empty.
    std::string text(std::string_view k, std::optional<std::string> def) const
    {
        const toml::node* n = get(k);
        if (!n) return def ? *def : required<std::string>(k, "a non-empty string");
        auto s = n->as_string();
        if (!s || (!def && s->get().empty())) fail(k, def ? "a string" : "a non-empty string");
        return s->get();
    }

    //! Index of the string value in `options`; no default = required.
    std::size_t choice(std::string_view k, std::optional<std::size_t> def,
                       const std::vector<std::string>& options) const
    {
        std::vector<std::string> quoted;
        for (const auto& o : options) quoted.push_back(str(o));
        const std::string expected = "one of " + join(quoted, " | ");
        const toml::node* n = get(k);
        if (!n) return def ? *def : required<std::size_t>(k, expected);
        auto s = n->as_string();
        const auto it = s ? std::find(options.begin(), options.end(), s->get()) : options.end();
        if (it == options.end()) fail(k, expected);
        return std::size_t(it - options.begin());
    }

    bool flag(std::string_view k, bool def) const
    {
        const toml::node* n = get(k);
        if (!n) return def;
        auto b = n->as_boolean();
        if (!b) fail(k, "true or false");
        return b->get();
    }

    //! An array of `count` finite numbers; `what` describes it with its unit, e.g. "[x, y] (m)".
    std::vector<double> numbers(std::string_view k, std::optional<std::vector<double>> def, std::size_t count,
                                const std::string& what) const
    {
        const std::string expected = "an array " + what + " of " + std::to_string(count) + " finite numbers";
        const toml::node* n = get(k);
        if (!n) return def ? *def : required<std::vector<double>>(k, expected);
        auto a = n->as_array();
        if (!a || a->size() != count) fail(k, expected);
        std::vector<double> out;
        for (auto&& e : *a) {
            auto i = e.as_integer();
            auto f = e.as_floating_point();
            out.push_back(i ? double(i->get()) : f ? f->get() : 0.0);
            if (!(i || f) || !std::isfinite(out.back())) fail(k, expected);
        }
        return out;
    }

    //! An array of at least `min_count` numbers, each within `b`; `unit` names the SI unit.
    std::vector<double> number_list(std::string_view k, std::vector<double> def, std::size_t min_count, Bound b,
                                    const std::string& unit) const
    {
        const std::string expected = "an array of at least " + std::to_string(min_count) + " numbers, each " +
                                     kBoundText[int(b)] + " (" + unit + ")";
        const toml::node* n = get(k);
        if (!n) return def;
        auto a = n->as_array();
        if (!a || a->size() < min_count) fail(k, expected);
        std::vector<double> out;
        for (auto&& e : *a) {
            auto i = e.as_integer();
            auto f = e.as_floating_point();
            const double v = i ? double(i->get()) : f ? f->get() : std::nan("");
            const bool ok =
                std::isfinite(v) && (b == Bound::finite || (b == Bound::non_negative && v >= 0) ||
                                     (b == Bound::positive && v > 0) || (b == Bound::fraction && v > 0 && v <= 1));
            if (!ok) fail(k, expected);
            out.push_back(v);
        }
        return out;
    }

    Vec2 vec2(std::string_view k, std::optional<Vec2> def, const std::string& what) const
    {
        std::optional<std::vector<double>> d;
        if (def) d = std::vector<double>{def->x, def->y};
        const auto v = numbers(k, d, 2, what);
        return {v[0], v[1]};
    }

    //! A box [x0, y0, x1, y1] in m with x1 > x0 and y1 > y0 (required).
    void box(std::string_view k, double& x0, double& y0, double& x1, double& y1) const
    {
        const auto b = numbers(k, {}, 4, "[x0, y0, x1, y1] (m)");
        if (!(b[2] > b[0] && b[3] > b[1])) fail(k, "a box [x0, y0, x1, y1] (m) with x1 > x0 and y1 > y0");
        x0 = b[0], y0 = b[1], x1 = b[2], y1 = b[3];
    }

    //! The sub-table `k` (absent if missing).
    Tab table(std::string_view k) const
    {
        const toml::node* n = get(k);
        if (n && !n->is_table()) fail(k, "a table [" + key(k) + "]");
        return Tab(file_, key(k), n ? n->as_table() : nullptr);
    }

    //! The array of tables `k` ([[k]]); empty if missing.
    std::vector<Tab> tables(std::string_view k) const
    {
        const toml::node* n = get(k);
        if (!n) return {};
        if (!n->is_array()) fail(k, "an array of tables [[" + key(k) + "]]");
        std::vector<Tab> out;
        for (auto&& e : *n->as_array()) {
            const std::string name = key(k) + "[" + std::to_string(out.size()) + "]";
            if (!e.is_table()) fail_at(file_, name, &e, "a table");
            out.emplace_back(file_, name, e.as_table());
        }
        return out;
    }

    const std::string& file() const { return file_; }

private:
    //! Fails for a missing required key; typed so that it fits in `def ? *def : required<T>(...)`.
    template <class T> [[noreturn]] T required(std::string_view k, const std::string& expected) const
    {
        fail(k, expected + "; the key is required");
    }

    const std::string& file_;
    std::string path_;
    const toml::table* t_;
};

template <class T> std::vector<std::string> names_of(const std::vector<T>& xs)
{
    std::vector<std::string> out;
    for (const auto& x : xs) out.push_back(x.name);
    return out;
}

//! Refuses `name` (at key k of t) unless it is one of `names` (a `what`, e.g. "[[material]]").
void require_name(const Tab& t, std::string_view k, const std::string& name, const std::vector<std::string>& names,
                  const std::string& what)
{
    if (std::find(names.begin(), names.end(), name) == names.end())
        t.fail(k, "the name of a defined " + what + " (" + (names.empty() ? "none defined" : join(names)) + ")");
}

//! Refuses `name` if it is already one of `names`.
void require_unique(const Tab& t, std::string_view k, const std::string& name, const std::vector<std::string>& names,
                    const std::string& what)
{
    if (std::find(names.begin(), names.end(), name) != names.end()) t.fail(k, "a name not used by another " + what);
}

const MaterialSpec& material_named(const SceneSpec& s, const std::string& name)
{
    return *std::find_if(s.materials.begin(), s.materials.end(), [&](const auto& m) { return m.name == name; });
}

// ---- the sections of a scene --------------------------------------------------------------------------

void read_header(const Tab& root, SceneSpec& s)
{
    const Tab t = root.table("scene");
    t.allow({"name", "seed", "gravity", "damping", "cohesion"});
    s.name = t.text("name", {});  // scene name (required)
    // the name becomes the default run directory runs/<name>-seed<seed>: keep it a plain file name
    const bool plain = s.name.find_first_of("/\\") == std::string::npos && s.name[0] != '.' &&
                       std::none_of(s.name.begin(), s.name.end(), [](unsigned char c) { return c < 32; });
    if (!plain) t.fail("name", "a plain file name (no '/', '\\' or control characters, not starting with '.')");
    s.seed = std::uint64_t(t.integer("seed", 1, 0, kInt64Max));           // random seed, integer >= 0
    s.gravity = t.vec2("gravity", Vec2{0.0, -9.81}, "[gx, gy] (m/s^2)");  // m/s^2
    s.damping = t.number("damping", 0.5, Bound::non_negative, "1/s");     // drag alpha, 1/s
    s.cohesion = CohesionMode(t.choice("cohesion", 0, kCohesionNames));   // where C0 sits, no unit
}

//! One [[material]] table; its name must not be one of `taken` (`what` names where those come from).
MaterialSpec read_material(const Tab& t, const std::vector<std::string>& taken, const std::string& what)
{
    const MaterialSpec d;
    t.allow({"name", "density", "kn", "ks", "mu", "c0", "eps_b", "bond"});
    MaterialSpec m;
    m.name = t.text("name", {});  // material name (required, unique)
    require_unique(t, "name", m.name, taken, what);
    m.density = t.number("density", d.density, Bound::positive, "kg/m^3");   // kg/m^3
    m.kn = t.number("kn", d.kn, Bound::positive, "N/m");                     // normal stiffness, N/m
    m.ks = t.number("ks", d.ks, Bound::non_negative, "N/m");                 // shear stiffness, N/m
    m.mu = t.number("mu", d.mu, Bound::non_negative, "dimensionless");       // friction coefficient
    m.c0 = t.number("c0", d.c0, Bound::non_negative, "N");                   // cohesion, N
    m.eps_b = t.number("eps_b", d.eps_b, Bound::positive, "dimensionless");  // bond breaking strain
    m.bond = BondRule(t.choice("bond", 0, kBondNames));                      // bonding rule, no unit
    return m;
}

//! Runs `f`; a ConfigError it throws gets "(included by FILE)" added to its message.
template <class F> void included_by(const std::string& file, F&& f)
{
    try {
        f();
    } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + " (included by " + file + ")");
    }
}

//! Puts `x` in place of the first of xs[0, n) that `same` matches, or else appends it.
template <class T, class Same> void replace_or_append(std::vector<T>& xs, std::size_t n, const T& x, Same same)
{
    const auto end = xs.begin() + std::ptrdiff_t(n);
    const auto it = std::find_if(xs.begin(), end, [&](const T& y) { return same(x, y); });
    if (it != end)
        *it = x;
    else
        xs.push_back(x);
}

//! The [[material]] tables of the included files, then the scene's own. Names are unique across the
//! included files and within the scene; a scene material with the name of an included one replaces it
//! (in its place, so material indices stay those of the included files).
void read_materials(const Tab& root, const std::vector<Tab>& included, SceneSpec& s)
{
    for (const Tab& inc : included)
        included_by(root.file(), [&] {
            for (const Tab& t : inc.tables("material"))
                s.materials.push_back(read_material(t, names_of(s.materials), "[[material]] of the included files"));
        });
    const std::size_t n_included = s.materials.size();
    std::vector<std::string> own;
    for (const Tab& t : root.tables("material")) {
        const MaterialSpec m = read_material(t, own, "[[material]]");
        own.push_back(m.name);
        replace_or_append(s.materials, n_included, m, [](const auto& a, const auto& b) { return a.name == b.name; });
    }
    if (s.materials.empty()) root.fail("material", "at least one [[material]] table");
}

bool same_pair(const PairRuleSpec& p, const PairRuleSpec& q)
{
    return (q.a == p.a && q.b == p.b) || (q.a == p.b && q.b == p.a);
}

//! One [[pair_rule]] table between materials of `s`; its pair must not be one of `taken`.
PairRuleSpec read_pair_rule(const Tab& t, const SceneSpec& s, const std::vector<PairRuleSpec>& taken)
{
    const MaterialSpec d;
    const auto materials = names_of(s.materials);
    t.allow({"a", "b", "kn", "ks", "mu", "c0", "eps_b", "bond", "within_layer"});
    PairRuleSpec p;
    p.a = t.text("a", {});  // material name (required)
    require_name(t, "a", p.a, materials, "[[material]]");
    p.b = t.text("b", {});  // material name (required, differs from a)
    require_name(t, "b", p.b, materials, "[[material]]");
    if (p.a == p.b) t.fail("b", "a material other than a = " + str(p.a));
    for (const auto& q : taken)
        if (same_pair(p, q)) t.fail("b", "a pair of materials without another [[pair_rule]]");
    const double kn = std::min(material_named(s, p.a).kn, material_named(s, p.b).kn);
    p.kn = t.number("kn", kn, Bound::positive, "N/m");                       // N/m, default the softer kn
    p.ks = t.number("ks", d.ks, Bound::non_negative, "N/m");                 // N/m
    p.mu = t.number("mu", d.mu, Bound::non_negative, "dimensionless");       // friction coefficient
    p.c0 = t.number("c0", d.c0, Bound::non_negative, "N");                   // N
    p.eps_b = t.number("eps_b", d.eps_b, Bound::positive, "dimensionless");  // bond breaking strain
    p.bond = t.flag("bond", false);                                          // a-b pairs may bond
    p.within_layer = t.flag("within_layer", false);                          // ... only in one layer
    if (p.within_layer && !p.bond) t.fail("within_layer", "false unless bond = true");
    return p;
}

//! The [[pair_rule]] tables of the included files, then the scene's own, between the merged materials; a
//! scene rule for the pair of an included one replaces it.
void read_pair_rules(const Tab& root, const std::vector<Tab>& included, SceneSpec& s)
{
    for (const Tab& inc : included)
        included_by(root.file(), [&] {
            for (const Tab& t : inc.tables("pair_rule")) s.pair_rules.push_back(read_pair_rule(t, s, s.pair_rules));
        });
    const std::size_t n_included = s.pair_rules.size();
    std::vector<PairRuleSpec> own;
    for (const Tab& t : root.tables("pair_rule")) {
        own.push_back(read_pair_rule(t, s, own));
        replace_or_append(s.pair_rules, n_included, own.back(), same_pair);
    }
}

//! `path` (the value `n` at `key` in `file`) made absolute, relative to the folder of `file`; it must name
//! an existing regular file, a `what` ("file", "TOML file").
std::string resolve_file(const std::string& file, const std::string& key, const toml::node* n, const std::string& path,
                         const std::string& what)
{
    fs::path p(path);
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (fs::is_directory(p, ec)) fail_at(file, key, n, "a " + what + ", not a directory (" + p.string() + ")");
    if (!fs::exists(p, ec)) fail_at(file, key, n, "an existing " + what + " (" + p.string() + " does not exist)");
    if (!fs::is_regular_file(p, ec)) fail_at(file, key, n, "a regular " + what + " (" + p.string() + " is not one)");
    return p.string();
}

//! The whole text of the file at `path`, a `what` ("scene file").
std::string read_text(const std::string& path, const std::string& what)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) throw ConfigError(path + ": cannot read the " + what);
    return text.str();
}

//! Where toml++ 3.3 could meet a non-ASCII character while looking for whitespace, which it classifies with
//! undefined behaviour (toml++ issues #190, #295; found by tests/fuzz): a non-ASCII byte outside strings and
//! comments (never valid TOML 1.0), or right after a backslash (and whitespace) in a """ string. A quote right
//! after a bare word (`x"...`, `a."..."`) opens no string here: toml++ scans such a word as one value, so the
//! rest of that line is checked too (only keys we refuse anyway can look like that). Returns the offset of the
//! first such byte, or npos.
std::size_t unsafe_for_toml(const std::string& t)
{
    enum { plain, comment, basic, literal, multi_basic, multi_literal } state = plain;
    bool bare = false;     // the last character was part of a bare word (key, number, date, ...)
    bool tainted = false;  // a quote came within a bare word: check the line to its end as plain text
    const auto at = [&](std::size_t i, const char* s) { return t.compare(i, std::strlen(s), s) == 0; };
    for (std::size_t i = 0; i < t.size(); ++i) {
        const char c = t[i];
        if (state == plain) {
            if ((unsigned char)c >= 0x80) return i;
            if (c == '\n')
                bare = tainted = false;
            else if (tainted)
                continue;
            else if ((c == '"' || c == '\'') && bare)
                tainted = true;
            else if (c == '#')
                state = comment;
            else if (at(i, "\"\"\""))
                state = multi_basic, i += 2;
            else if (at(i, "'''"))
                state = multi_literal, i += 2;
            else if (c == '"')
                state = basic;
            else if (c == '\'')
                state = literal;
            else
                bare = std::strchr(" \t\r=[]{},", c) == nullptr;
        } else if (state == comment || state == basic || state == literal) {
            if (c == '\n' || (state == basic && c == '"') || (state == literal && c == '\''))
                state = plain, bare = false;
            else if (state == basic && c == '\\')
                ++i;                                     // an escape: \" does not end the string
        } else if (c == '\\' && state == multi_basic) {  // toml++ looks for whitespace after it
            std::size_t j = t.find_first_not_of(" \t\r", i + 1);
            if (j != std::string::npos && t[j] == '\n') j = t.find_first_not_of(" \t\r\n", j);  // line-ending
            if (j != std::string::npos && (unsigned char)t[j] >= 0x80) return j;
            ++i;
        } else if (at(i, state == multi_basic ? "\"\"\"" : "'''")) {
            i += 2;
            for (int extra = 0; extra < 2 && i + 1 < t.size() && t[i + 1] == t[i]; ++extra) ++i;  // """a"""" ends a"
            state = plain, bare = false;
        }
    }
    return std::string::npos;
}

//! TOML text parsed, `name` standing for the file in messages and node sources.
toml::table parse_toml(const std::string& text, const std::string& name)
{
    if (const std::size_t i = unsafe_for_toml(text); i != std::string::npos) {
        const std::size_t line_start = text.rfind('\n', i) + 1;  // npos + 1 = 0 on the first line
        const auto column = std::count_if(text.begin() + std::ptrdiff_t(line_start), text.begin() + std::ptrdiff_t(i),
                                          [](char c) { return ((unsigned char)c & 0xC0) != 0x80; }) +
                            1;
        throw ConfigError(name + ":" +
                          std::to_string(std::count(text.begin(), text.begin() + std::ptrdiff_t(i), '\n') + 1) + ":" +
                          std::to_string(column) + ": TOML syntax error: a non-ASCII character outside strings " +
                          "and comments, or right after a line-ending backslash: expected ASCII there");
    }
    try {
        return toml::parse(text, std::string_view(name));
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw ConfigError(name + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                          ": TOML syntax error: " + std::string(e.description()));
    }
}

//! A file named by the top-level `include`: its absolute path (as in messages) and its TOML.
struct Included {
    std::string path;
    toml::table root;
};

//! The files named by `include = ["a.toml", ...]` of `top` (relative to the folder of its file), parsed and
//! checked to hold only [[material]] and [[pair_rule]] tables (one level: no include in an included file).
std::vector<Included> read_includes(const Tab& top)
{
    std::vector<Included> out;
    const toml::node* n = top.get("include");
    if (!n) return out;
    const std::string expected =
        "an array of TOML file names [\"a.toml\", ...], relative to the folder of " + top.file();
    if (!n->is_array()) top.fail("include", expected);
    for (const toml::node& e : *n->as_array()) {
        if (!e.is_string() || e.as_string()->get().empty()) fail_at(top.file(), "include", &e, expected);
        const std::string path = resolve_file(top.file(), "include", &e, e.as_string()->get(), "TOML file");
        std::error_code ec;
        if (std::filesystem::equivalent(path, top.file(), ec))
            top.fail("include",
                     "not the scene file itself (an include cycle: " + top.file() + " includes " + path + ")");
        included_by(top.file(), [&] {
            out.push_back({path, parse_toml(read_text(path, "included file"), path)});
            const Tab t(out.back().path, "", &out.back().root);
            if (const toml::node* inner = out.back().root.get("include")) {
                // includes do not nest; one that leads back to the scene is named as the cycle it is
                bool back = false;
                if (inner->is_array())
                    for (const toml::node& f : *inner->as_array())
                        if (f.is_string()) {
                            const std::filesystem::path again =
                                std::filesystem::path(path).parent_path() / f.as_string()->get();
                            back = back || std::filesystem::equivalent(again, top.file(), ec);
                        }
                t.fail("include", back ? "no include in an included file (an include cycle: " + top.file() +
                                             " includes " + path + ", which includes " + top.file() + " again)"
                                       : "no include in an included file (includes do not nest)");
            }
            t.allow({"material", "pair_rule"}, "in an included file");
            if (out.back().root.empty())
                t.fail("material", "at least one [[material]] or [[pair_rule]] table in an included file");
        });
    }
    return out;
}

void read_particles(const Tab& root, SceneSpec& s)
{
    const Tab t = root.table("particles");
    t.allow({"source", "pack", "hex", "file"});
    const std::size_t source = t.choice("source", {}, kSourceNames);  // particle source, no unit
    s.particles.source = ParticleSource(source);
    const std::string& chosen = kSourceNames[source];
    const std::string because = " because particles.source = " + str(chosen);
    if (!t.has(chosen)) t.fail(chosen, "a table [particles." + chosen + "]" + because);
    for (const std::string& name : kSourceNames)
        if (name != chosen && t.has(name)) t.fail(name, "no table [particles." + name + "]" + because);
    const auto materials = names_of(s.materials);
    if (s.particles.source == ParticleSource::pack) {
        const Tab p = t.table("pack");
        PackSpec& k = s.particles.pack;
        p.allow({"box", "radius_min", "radius_max", "radius_classes", "layer_thickness", "material"});
        p.box("box", k.x0, k.y0, k.x1, k.y1);                             // m (required)
        k.radius_min = p.number("radius_min", {}, Bound::positive, "m");  // m (required)
        k.radius_max = p.number("radius_max", {}, Bound::positive, "m");  // m (required)
        if (k.radius_min > k.radius_max) p.fail("radius_min", "at most radius_max = " + num(k.radius_max));
        if (k.x1 - k.x0 < 2 * k.radius_max)
            p.fail("box", "a box at least 2 * radius_max = " + num(2 * k.radius_max) + " m wide");
        const double most = (k.x1 - k.x0) * (k.y1 - k.y0) / (M_PI * k.radius_min * k.radius_min);
        if (most > kMaxParticles)
            p.fail("radius_min", "a radius that gives at most " + num(kMaxParticles) + " particles in the box (up to " +
                                     num(std::round(most)) + " here)");
        k.radius_classes = int(p.integer("radius_classes", k.radius_classes, 0));  // count, 0 = continuous
        k.layer_thickness = p.number("layer_thickness", k.layer_thickness, Bound::non_negative, "m");  // m
        k.material = p.text("material", {});  // material name (required)
        require_name(p, "material", k.material, materials, "[[material]]");
    } else if (s.particles.source == ParticleSource::hex) {
        const Tab h = t.table("hex");
        HexSpec& k = s.particles.hex;
        h.allow({"rows", "cols", "radius", "origin", "material"});
        k.rows = int(h.integer("rows", {}, 1));  // count (required)
        k.cols = int(h.integer("cols", {}, 1));  // count (required)
        if (double(k.rows) * k.cols > kMaxParticles)
            h.fail("cols", "rows * cols at most " + num(kMaxParticles) + " particles");
        k.radius = h.number("radius", {}, Bound::positive, "m");  // m (required)
        k.origin = h.vec2("origin", Vec2{}, "[x, y] (m)");        // first disc centre, m
        k.material = h.text("material", {});                      // material name (required)
        require_name(h, "material", k.material, materials, "[[material]]");
    } else {
        const Tab f = t.table("file");
        FileSpec& k = s.particles.file;
        f.allow({"path", "material"});
        k.path = resolve_file(f.file(), f.key("path"), f.get("path"), f.text("path", {}), "file");  // CSV, relative
        k.material = f.text("material", "");  // material name for rows without a material column
        if (!k.material.empty()) require_name(f, "material", k.material, materials, "[[material]]");
    }
}

void read_bodies(const Tab& root, SceneSpec& s)
{
    for (const Tab& t : root.tables("body")) {
        t.allow({"name", "velocity"});
        BodySpec b;
        b.name = t.text("name", {});  // body name (required, unique)
        require_unique(t, "name", b.name, names_of(s.bodies), "[[body]]");
        b.velocity = t.vec2("velocity", Vec2{}, "[vx, vy] (m/s)");  // m/s
        s.bodies.push_back(b);
    }
    const auto bodies = names_of(s.bodies);
    for (const Tab& t : root.tables("wall")) {
        t.allow({"name", "from", "to", "kn", "body"});
        WallSpec w;
        w.name = t.text("name", {});  // wall name (required, unique)
        require_unique(t, "name", w.name, names_of(s.walls), "[[wall]]");
        w.from = t.vec2("from", {}, "[x, y] (m)");  // end point, m (required)
        w.to = t.vec2("to", {}, "[x, y] (m)");      // end point, m (required, differs from `from`)
        if (w.from.x == w.to.x && w.from.y == w.to.y)
            t.fail("to", "a point other than from = " + vec({w.from.x, w.from.y}));
        w.kn = t.number("kn", 0.0, Bound::non_negative, "N/m");  // N/m, 0 = the stiffest material kn
        w.body = t.text("body", "");                             // body name, "" = fixed
        if (!w.body.empty()) require_name(t, "body", w.body, bodies, "[[body]]");
        s.walls.push_back(w);
    }
    for (const Tab& t : root.tables("kinematic")) {
        t.allow({"body", "box"});
        KinematicSpec k;
        k.body = t.text("body", {});  // body name (required)
        require_name(t, "body", k.body, bodies, "[[body]]");
        t.box("box", k.x0, k.y0, k.x1, k.y1);  // selection box, m (required)
        s.kinematic.push_back(k);
    }
}

void read_run(const Tab& root, SceneSpec& s)
{
    const Tab t = root.table("time");
    t.allow({"dt", "safety", "min_coordination", "estimate"});
    const toml::node* dt = t.get("dt");  // time step, s, or "auto"
    s.time.dt_auto = !dt || (dt->is_string() && dt->as_string()->get() == "auto");
    if (!s.time.dt_auto) s.time.dt = t.number("dt", {}, Bound::positive, "s", " or \"auto\"");
    s.time.safety = t.number("safety", s.time.safety, Bound::fraction, "dimensionless");       // of the critical step
    s.time.min_coordination = int(t.integer("min_coordination", s.time.min_coordination, 1));  // contacts
    s.time.estimate = StepEstimate(t.choice("estimate", 0, kEstimateNames));  // critical-step estimate, no unit

    const Tab g = root.table("stages");
    StagesSpec& st = s.stages;
    g.allow({"settle_time", "settle_max_speed", "bond_at", "bond_tolerance", "run_time"});
    st.settle_time = g.number("settle_time", 0.0, Bound::non_negative, "s");              // s of model time
    st.settle_max_speed = g.number("settle_max_speed", 0.0, Bound::non_negative, "m/s");  // m/s
    st.bond_at = BondAt(g.choice("bond_at", 0, kBondAtNames));                            // when bonds form
    st.bond_tolerance = g.number("bond_tolerance", 0.0, Bound::non_negative, "m");        // m
    st.run_time = g.number("run_time", 0.0, Bound::non_negative, "s");                    // s of model time
    if (st.bond_at == BondAt::after_settle && st.settle_time == 0)
        g.fail("bond_at", "\"start\" when stages.settle_time = 0 (there is no settling stage)");

    const Tab n = root.table("neighbour");
    n.allow({"skin", "reorder_every"});
    s.neighbour.skin = n.number("skin", 0.0, Bound::non_negative, "m");                         // m, 0 = auto
    s.neighbour.reorder_every = int(n.integer("reorder_every", s.neighbour.reorder_every, 0));  // rebuilds

    const Tab u = root.table("guard");
    u.allow({"max_speed", "check_every", "domain"});
    s.guard.max_speed = u.number("max_speed", s.guard.max_speed, Bound::positive, "m/s");  // m/s
    s.guard.check_every = int(u.integer("check_every", s.guard.check_every, 1));           // steps
    const toml::node* dom = u.get("domain");  // "none" or a box [x0, y0, x1, y1], m
    if (dom && dom->is_string() && dom->as_string()->get() != "none")
        u.fail("domain", "\"none\" or a box [x0, y0, x1, y1] (m) with x1 > x0 and y1 > y0");
    if (dom && !dom->is_string())
        u.box("domain", s.guard.domain_x0, s.guard.domain_y0, s.guard.domain_x1, s.guard.domain_y1);

    const Tab o = root.table("output");
    o.allow({"snapshot_every", "progress_every", "thermo_every", "checkpoint_every_slip", "checkpoint_every_time",
             "checkpoint_every_wall"});
    s.output.snapshot_every = o.number("snapshot_every", 0.0, Bound::non_negative, "s");  // s of model time
    s.output.progress_every = o.number("progress_every", s.output.progress_every, Bound::non_negative, "s");  // wall s
    s.output.thermo_every = long(o.integer("thermo_every", s.output.thermo_every, 0));  // steps, 0 = none
    // restart checkpoints: by slip in a fault-fold scene, by model time in any other
    const bool ff = s.fault_fold.enabled;
    if (o.has(ff ? "checkpoint_every_time" : "checkpoint_every_slip"))
        o.fail(ff ? "checkpoint_every_time" : "checkpoint_every_slip",
               ff ? "no such key in a [fault_fold] scene (use output.checkpoint_every_slip, m of slip)"
                  : "a key of [fault_fold] scenes only (use output.checkpoint_every_time, s of model time)");
    OutputSpec& out = s.output;
    out.checkpoint_every_slip =
        o.number("checkpoint_every_slip", out.checkpoint_every_slip, Bound::non_negative, "m of slip");
    out.checkpoint_every_time =
        o.number("checkpoint_every_time", out.checkpoint_every_time, Bound::non_negative, "s of model time");
    out.checkpoint_every_wall =
        o.number("checkpoint_every_wall", out.checkpoint_every_wall, Bound::non_negative, "s of wall time");
}

void read_fault_fold(const Tab& root, SceneSpec& s)
{
    if (!root.has("fault_fold")) return;
    for (const char* k : {"particles", "body", "wall", "kinematic", "stages"})
        if (root.has(k))
            root.fail(k, std::string("no [") + k + "] in a [fault_fold] scene (the fault-fold builder makes it)");
    const Tab t = root.table("fault_fold");
    FaultFoldSpec& f = s.fault_fold;
    t.allow({"resolution",
             "width",
             "height",
             "dip",
             "tip_x",
             "hanging_wall",
             "slip",
             "slip_rate",
             "radius_min",
             "radius_max",
             "radius_classes",
             "layer_thickness",
             "cover",
             "growth",
             "growth_material",
             "growth_interval",
             "sea_level_offset",
             "early_late_slip",
             "bond_tolerance",
             "merge_top_sliver",
             "grip_eps_b",
             "settle_time",
             "settle_max_speed",
             "deposit_settle_time",
             "deposit_settle_speed",
             "snapshot_every",
             "frame_every"});
    const FaultFoldSpec d;
    f.enabled = true;
    f.resolution = Resolution(t.choice("resolution", 2, resolution_names()));  // radii x1, x2, x4
    f.width = t.number("width", d.width, Bound::positive, "m");                // section width, m
    f.height = t.number("height", d.height, Bound::positive, "m");             // cover thickness, m
    f.dip = t.number("dip", d.dip, Bound::positive, "degrees");                // fault dip, degrees
    if (f.dip >= 90) t.fail("dip", "a dip in (0, 90) degrees");
    f.tip_x = t.number("tip_x", f.width / 2, Bound::positive, "m");  // fault tip, m from the left
    if (f.tip_x >= f.width) t.fail("tip_x", "a position inside the section (< width = " + num(f.width) + " m)");
    f.hanging_wall_right = t.choice("hanging_wall", 0, kSideNames) == 0;       // side of the hanging wall
    f.slip = t.number("slip", d.slip, Bound::positive, "m");                   // total fault slip, m
    f.slip_rate = t.number("slip_rate", d.slip_rate, Bound::positive, "m/s");  // m/s of model time
    f.radius_min = t.number("radius_min", d.radius_min, Bound::positive, "m at paper resolution");
    f.radius_max = t.number("radius_max", d.radius_max, Bound::positive, "m at paper resolution");
    if (f.radius_min > f.radius_max) t.fail("radius_min", "at most radius_max = " + num(f.radius_max));
    const double most = f.width * f.height / (M_PI * std::pow(f.scale() * f.radius_min, 2));
    if (most > kMaxParticles)
        t.fail("width", "a section of at most " + num(kMaxParticles) + " particles (up to " + num(std::round(most)) +
                            " here, width * height / (pi * r_min^2) at this resolution)");
    // the basement rows reach past the section by the slip (build_fault_fold): refuse before allocating
    if (f.slip > 10 * f.width)
        t.fail("slip", "at most 10 x width = " + num(10 * f.width) +
                           " m (a larger slip carries the hanging wall far out of the section)");
    const double basement = (f.width + 2 * f.slip + 12 * f.scale() * f.radius_max) / (2 * f.scale() * f.radius_min);
    if (basement > kMaxParticles)
        t.fail("slip", "a basement of at most " + num(kMaxParticles) + " discs (about " + num(std::round(basement)) +
                           " here, (width + 2 slip) / (2 r_min) at this resolution)");
    f.radius_classes = int(t.integer("radius_classes", d.radius_classes, 0));  // count, 0 = continuous
    f.layer_thickness = t.number("layer_thickness", d.layer_thickness, Bound::positive, "m at paper resolution");
    const auto materials = names_of(s.materials);
    f.cover = t.text("cover", {});  // pregrowth material name
    require_name(t, "cover", f.cover, materials, "[[material]]");
    f.growth = Growth(t.choice("growth", 1, kGrowthNames));  // growth strata style
    f.growth_material = t.text("growth_material", "");       // weak growth material
    if (f.growth == Growth::weak) {
        if (f.growth_material.empty()) t.fail("growth_material", "a [[material]] name when growth = \"weak\"");
        require_name(t, "growth_material", f.growth_material, materials, "[[material]]");
    }
    f.growth_interval = t.number("growth_interval", d.growth_interval, Bound::positive, "m of slip");
    f.sea_level_offset = t.number("sea_level_offset", d.sea_level_offset, Bound::finite, "m");  // above the top
    f.early_late_slip = t.number("early_late_slip", d.early_late_slip, Bound::non_negative, "m of slip");
    f.bond_tolerance = t.number("bond_tolerance", d.bond_tolerance, Bound::non_negative, "m at paper resolution");
    f.merge_top_sliver = t.flag("merge_top_sliver", d.merge_top_sliver);  // thin top layer joins the next
    f.grip_eps_b = t.number("grip_eps_b", d.grip_eps_b, Bound::positive, "dimensionless");  // basement grip
    f.settle_time = t.number("settle_time", d.settle_time, Bound::non_negative, "s");       // s of model time
    f.settle_max_speed = t.number("settle_max_speed", d.settle_max_speed, Bound::non_negative, "m/s");
    f.deposit_settle_time = t.number("deposit_settle_time", d.deposit_settle_time, Bound::non_negative, "s");
    f.deposit_settle_speed = t.number("deposit_settle_speed", d.deposit_settle_speed, Bound::non_negative, "m/s");
    f.snapshot_every = t.number("snapshot_every", d.snapshot_every, Bound::positive, "m of slip");
    f.frame_every = t.number("frame_every", d.frame_every, Bound::positive, "m of slip");
}

//! [lab]: the virtual rock laboratory (core/lab_spec.hpp). A lab scene has no particles or bodies
//! of its own: `stratadem lab` cuts the sample and builds the platens.
void read_lab(const Tab& root, SceneSpec& s)
{
    if (!root.has("lab")) return;
    for (const char* k : {"particles", "body", "wall", "kinematic", "stages", "fault_fold"})
        if (root.has(k)) root.fail(k, std::string("no [") + k + "] in a [lab] scene (the lab builds its own sample)");
    const Tab t = root.table("lab");
    t.allow({"material",      "resolution",      "radius_min",      "radius_max",   "radius_classes",
             "packing",       "bond_tolerance",  "preload",         "relax_time",   "width_diameters",
             "aspect",        "strain_per_step", "ramp_steps",      "max_strain",   "stop_fraction",
             "confining",     "servo_gain",      "ke_ratio_max",    "record_every", "repose_width_diameters",
             "repose_aspect", "repose_time",     "repose_max_speed"});
    LabSpec& l = s.lab;
    const LabSpec d;
    l.enabled = true;
    l.material = t.text("material", {});  // material under test
    require_name(t, "material", l.material, names_of(s.materials), "[[material]]");
    l.resolution = Resolution(t.choice("resolution", 0, resolution_names()));  // radii x1, x2, x4
    l.radius_min = t.number("radius_min", d.radius_min, Bound::positive, "m at paper resolution");
    l.radius_max = t.number("radius_max", d.radius_max, Bound::positive, "m at paper resolution");
    if (l.radius_min > l.radius_max) t.fail("radius_min", "at most radius_max = " + num(l.radius_max));
    l.radius_classes = int(t.integer("radius_classes", d.radius_classes, 0));  // count, 0 = continuous
    l.packing = LabPacking(t.choice("packing", 0, kPackingNames));             // sample generator
    l.bond_tolerance = t.number("bond_tolerance", d.bond_tolerance, Bound::non_negative, "m at paper resolution");
    l.preload = t.number("preload", d.preload, Bound::non_negative, "Pa");
    l.relax_time = t.number("relax_time", d.relax_time, Bound::non_negative, "s of model time");
    l.width_diameters = t.number("width_diameters", d.width_diameters, Bound::positive, "mean element diameters");
    if (l.width_diameters < 15) t.fail("width_diameters", "at least 15 mean element diameters");
    l.aspect = t.number("aspect", d.aspect, Bound::positive, "height / width, dimensionless");
    if (l.width_diameters * l.width_diameters * l.aspect > kMaxParticles)  // the sample's elements, about
        t.fail("width_diameters", "a sample of at most " + num(kMaxParticles) +
                                      " elements (width_diameters^2 * aspect = " +
                                      num(l.width_diameters * l.width_diameters * l.aspect) + " here)");
    l.strain_per_step = t.number("strain_per_step", d.strain_per_step, Bound::positive, "strain per time step");
    if (l.strain_per_step > 1e-5) t.fail("strain_per_step", "at most 1e-5 per step (quasi-static loading)");
    l.ramp_steps = long(t.integer("ramp_steps", d.ramp_steps, 0));  // time steps
    l.max_strain = t.number("max_strain", d.max_strain, Bound::fraction, "axial strain, dimensionless");
    l.stop_fraction = t.number("stop_fraction", d.stop_fraction, Bound::fraction, "of the peak stress");
    l.confining = t.number_list("confining", d.confining, 1, Bound::non_negative, "Pa");  // biaxial sigma_3, Pa
    l.servo_gain = t.number("servo_gain", d.servo_gain, Bound::fraction, "of the stress error per step");
    l.ke_ratio_max = t.number("ke_ratio_max", d.ke_ratio_max, Bound::positive, "kinetic / elastic energy");
    l.record_every = long(t.integer("record_every", d.record_every, 1));  // time steps
    l.repose_width_diameters =
        t.number("repose_width_diameters", d.repose_width_diameters, Bound::positive, "mean element diameters");
    l.repose_aspect = t.number("repose_aspect", d.repose_aspect, Bound::positive, "height / width, dimensionless");
    if (l.repose_width_diameters * l.repose_width_diameters * l.repose_aspect > kMaxParticles)
        t.fail("repose_width_diameters",
               "a column of at most " + num(kMaxParticles) + " elements (repose_width_diameters^2 * repose_aspect = " +
                   num(l.repose_width_diameters * l.repose_width_diameters * l.repose_aspect) + " here)");
    l.repose_time = t.number("repose_time", d.repose_time, Bound::positive, "s of model time");
    l.repose_max_speed = t.number("repose_max_speed", d.repose_max_speed, Bound::positive, "m/s");
}

// ---- --set overrides ------------------------------------------------------------------------------------

std::string trim(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

bool is_index(const std::string& s)
{
    return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

//! "material[0].kn" or "material.0.kn" -> {"material", "0", "kn"}; empty if malformed.
std::vector<std::string> split_key(const std::string& dotted)
{
    std::string flat;  // with "[n]" turned into ".n"
    for (std::size_t i = 0; i < dotted.size(); ++i) {
        if (dotted[i] != '[') {
            flat += dotted[i];
            continue;
        }
        const auto close = dotted.find(']', i);
        if (close == std::string::npos || !is_index(dotted.substr(i + 1, close - i - 1))) return {};
        flat += "." + dotted.substr(i + 1, close - i - 1);
        i = close;
    }
    std::vector<std::string> parts;
    for (std::size_t b = 0;;) {
        const auto e = flat.find('.', b);
        parts.push_back(flat.substr(b, e == std::string::npos ? std::string::npos : e - b));
        if (parts.back().empty()) return {};
        if (e == std::string::npos) return parts;
        b = e + 1;
    }
}

void apply_override(toml::table& root, const std::string& file, const std::string& item)
{
    const auto eq = item.find('=');
    if (eq == std::string::npos)
        throw ConfigError(file, trim(item), "(missing)", "key=value (in --set " + str(item) + ")");
    const std::string dotted = trim(item.substr(0, eq)), text = trim(item.substr(eq + 1));
    const auto parts = split_key(dotted);
    if (parts.empty())
        throw ConfigError(file, dotted, str(text), "a dotted key such as time.dt or material[0].kn (in --set)");

    toml::table parsed;
    try {
        if (unsafe_for_toml(text) == std::string::npos) parsed = toml::parse("v = " + text, std::string_view("--set"));
    } catch (const toml::parse_error&) {
        parsed.clear();
    }
    toml::table holder;  // the value to assign sits in holder["v"]
    if (parsed.size() == 1 && parsed.get("v"))
        holder.insert_or_assign("v", std::move(*parsed.get("v")));
    else
        holder.insert_or_assign("v", text);
    toml::node& value = *holder.get("v");

    toml::node* cur = &root;
    std::string at;  // the key path walked so far, for messages
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        const bool last = i + 1 == parts.size();
        if (auto* t = cur->as_table()) {
            at += (at.empty() ? "" : ".") + part;
            if (last)
                t->insert_or_assign(part, std::move(value));
            else
                cur = &t->emplace<toml::table>(part).first->second;
        } else if (auto* a = cur->as_array(); a && is_index(part)) {
            const std::size_t idx = std::stoul(part);
            if (idx >= a->size())
                throw ConfigError(file, at + "[" + part + "]", "(missing)",
                                  "an index below " + std::to_string(a->size()) + " (in --set " + dotted + ")");
            at += "[" + part + "]";
            if (last)
                a->replace(a->cbegin() + std::ptrdiff_t(idx), std::move(value));
            else
                cur = a->get(idx);
        } else {
            throw ConfigError(file, at, show(*cur), "a table that can hold '" + part + "' (in --set " + dotted + ")");
        }
    }
}

// ---- to_toml ---------------------------------------------------------------------------------------------

class Writer {
public:
    void section(const std::string& header) { os_ << (os_.tellp() > 0 ? "\n" : "") << header << "\n"; }
    void put(const char* key, const std::string& literal) { os_ << key << " = " << literal << "\n"; }
    std::string text() const { return os_.str(); }

private:
    std::ostringstream os_;
};

std::string whole(std::int64_t v)
{
    return std::to_string(v);
}
std::string flag(bool v)
{
    return v ? "true" : "false";
}
std::string pair(Vec2 v)
{
    return vec({v.x, v.y});
}

}  // namespace

SceneSpec parse_scene(const std::string& toml_text, const std::string& name_for_errors,
                      const std::vector<std::string>& overrides, std::optional<std::uint64_t> seed)
{
    toml::table root = parse_toml(toml_text, name_for_errors);
    if (root.empty())
        throw ConfigError(name_for_errors, "scene", "(empty file)", "a scene with at least [scene] and [[material]]");
    for (const auto& o : overrides) apply_override(root, name_for_errors, o);

    SceneSpec s;
    s.source_file = name_for_errors;
    const Tab top(name_for_errors, "", &root);
    top.allow({"scene", "material", "pair_rule", "particles", "body", "wall", "kinematic", "time", "stages",
               "neighbour", "guard", "output", "fault_fold", "include", "lab"});
    read_header(top, s);
    const std::vector<Included> includes = read_includes(top);
    std::vector<Tab> included;
    for (const Included& inc : includes) included.emplace_back(inc.path, "", &inc.root);
    read_materials(top, included, s);
    read_pair_rules(top, included, s);
    read_fault_fold(top, s);
    read_lab(top, s);
    if (!s.fault_fold.enabled && !s.lab.enabled) read_particles(top, s);
    read_bodies(top, s);
    read_run(top, s);
    if (seed) {
        if (*seed > std::uint64_t(kInt64Max))
            throw ConfigError(name_for_errors, "scene.seed", std::to_string(*seed),
                              "an integer >= 0 and <= " + std::to_string(kInt64Max) + " (from --seed)");
        s.seed = *seed;
    }
    s.resolved_toml = to_toml(s);
    if (!includes.empty()) {  // provenance: say where the merged materials came from
        std::vector<std::string> paths;
        for (const Included& inc : includes) paths.push_back(str(inc.path));
        s.resolved_toml.insert(s.resolved_toml.find('\n') + 1,
                               "# [[material]] and [[pair_rule]] merged from include = [" + join(paths) + "]\n");
    }
    return s;
}

SceneSpec read_scene(const std::string& path, const std::vector<std::string>& overrides,
                     std::optional<std::uint64_t> seed)
{
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a scene TOML file");
    if (!fs::exists(path, ec)) throw ConfigError(path + ": scene file does not exist");
    return parse_scene(read_text(path, "scene file"), path, overrides, seed);
}

std::string to_toml(const SceneSpec& s)
{
    Writer w;
    w.section("# stratadem scene, resolved: every key written, SI units\n[scene]");
    w.put("name", str(s.name));
    w.put("seed", whole(std::int64_t(s.seed)));
    w.put("gravity", pair(s.gravity));
    w.put("damping", num(s.damping));
    w.put("cohesion", str(kCohesionNames[std::size_t(s.cohesion)]));
    for (const auto& m : s.materials) {
        w.section("[[material]]");
        w.put("name", str(m.name));
        w.put("density", num(m.density));
        w.put("kn", num(m.kn));
        w.put("ks", num(m.ks));
        w.put("mu", num(m.mu));
        w.put("c0", num(m.c0));
        w.put("eps_b", num(m.eps_b));
        w.put("bond", str(kBondNames[std::size_t(m.bond)]));
    }
    for (const auto& p : s.pair_rules) {
        w.section("[[pair_rule]]");
        w.put("a", str(p.a));
        w.put("b", str(p.b));
        w.put("kn", num(p.kn));
        w.put("ks", num(p.ks));
        w.put("mu", num(p.mu));
        w.put("c0", num(p.c0));
        w.put("eps_b", num(p.eps_b));
        w.put("bond", flag(p.bond));
        w.put("within_layer", flag(p.within_layer));
    }
    if (s.fault_fold.enabled) {
        const FaultFoldSpec& f = s.fault_fold;
        w.section("[fault_fold]");
        w.put("resolution", str(to_string(f.resolution)));
        w.put("width", num(f.width));
        w.put("height", num(f.height));
        w.put("dip", num(f.dip));
        w.put("tip_x", num(f.tip_x));
        w.put("hanging_wall", str(f.hanging_wall_right ? "right" : "left"));
        w.put("slip", num(f.slip));
        w.put("slip_rate", num(f.slip_rate));
        w.put("radius_min", num(f.radius_min));
        w.put("radius_max", num(f.radius_max));
        w.put("radius_classes", whole(f.radius_classes));
        w.put("layer_thickness", num(f.layer_thickness));
        w.put("cover", str(f.cover));
        w.put("growth", str(kGrowthNames[std::size_t(f.growth)]));
        w.put("growth_material", str(f.growth_material));
        w.put("growth_interval", num(f.growth_interval));
        w.put("sea_level_offset", num(f.sea_level_offset));
        w.put("early_late_slip", num(f.early_late_slip));
        w.put("bond_tolerance", num(f.bond_tolerance));
        w.put("merge_top_sliver", flag(f.merge_top_sliver));
        w.put("grip_eps_b", num(f.grip_eps_b));
        w.put("settle_time", num(f.settle_time));
        w.put("settle_max_speed", num(f.settle_max_speed));
        w.put("deposit_settle_time", num(f.deposit_settle_time));
        w.put("deposit_settle_speed", num(f.deposit_settle_speed));
        w.put("snapshot_every", num(f.snapshot_every));
        w.put("frame_every", num(f.frame_every));
    }
    if (s.lab.enabled) {
        const LabSpec& l = s.lab;
        std::vector<std::string> sig;
        for (double c : l.confining) sig.push_back(num(c));
        w.section("[lab]");
        w.put("material", str(l.material));
        w.put("resolution", str(to_string(l.resolution)));
        w.put("radius_min", num(l.radius_min));
        w.put("radius_max", num(l.radius_max));
        w.put("radius_classes", whole(l.radius_classes));
        w.put("packing", str(kPackingNames[std::size_t(l.packing)]));
        w.put("bond_tolerance", num(l.bond_tolerance));
        w.put("preload", num(l.preload));
        w.put("relax_time", num(l.relax_time));
        w.put("width_diameters", num(l.width_diameters));
        w.put("aspect", num(l.aspect));
        w.put("strain_per_step", num(l.strain_per_step));
        w.put("ramp_steps", whole(l.ramp_steps));
        w.put("max_strain", num(l.max_strain));
        w.put("stop_fraction", num(l.stop_fraction));
        w.put("confining", "[" + join(sig) + "]");
        w.put("servo_gain", num(l.servo_gain));
        w.put("ke_ratio_max", num(l.ke_ratio_max));
        w.put("record_every", whole(l.record_every));
        w.put("repose_width_diameters", num(l.repose_width_diameters));
        w.put("repose_aspect", num(l.repose_aspect));
        w.put("repose_time", num(l.repose_time));
        w.put("repose_max_speed", num(l.repose_max_speed));
    }
    const std::string& source = kSourceNames[std::size_t(s.particles.source)];
    if (!s.fault_fold.enabled && !s.lab.enabled) {
        w.section("[particles]");
        w.put("source", str(source));
        w.section("[particles." + source + "]");
        if (s.particles.source == ParticleSource::pack) {
            const PackSpec& k = s.particles.pack;
            w.put("box", vec({k.x0, k.y0, k.x1, k.y1}));
            w.put("radius_min", num(k.radius_min));
            w.put("radius_max", num(k.radius_max));
            w.put("radius_classes", whole(k.radius_classes));
            w.put("layer_thickness", num(k.layer_thickness));
            w.put("material", str(k.material));
        } else if (s.particles.source == ParticleSource::hex) {
            const HexSpec& k = s.particles.hex;
            w.put("rows", whole(k.rows));
            w.put("cols", whole(k.cols));
            w.put("radius", num(k.radius));
            w.put("origin", pair(k.origin));
            w.put("material", str(k.material));
        } else {
            w.put("path", str(s.particles.file.path));
            w.put("material", str(s.particles.file.material));
        }
    }
    for (const auto& b : s.bodies) {
        w.section("[[body]]");
        w.put("name", str(b.name));
        w.put("velocity", pair(b.velocity));
    }
    for (const auto& x : s.walls) {
        w.section("[[wall]]");
        w.put("name", str(x.name));
        w.put("from", pair(x.from));
        w.put("to", pair(x.to));
        w.put("kn", num(x.kn));
        w.put("body", str(x.body));
    }
    for (const auto& k : s.kinematic) {
        w.section("[[kinematic]]");
        w.put("body", str(k.body));
        w.put("box", vec({k.x0, k.y0, k.x1, k.y1}));
    }
    w.section("[time]");
    w.put("dt", s.time.dt_auto ? str("auto") : num(s.time.dt));
    w.put("safety", num(s.time.safety));
    w.put("min_coordination", whole(s.time.min_coordination));
    // written only when not the default: resolved configs (and so the checkpoints of runs made before
    // the key existed, which resume only under the same text) stay as they were for "global"
    if (s.time.estimate != StepEstimate::global) w.put("estimate", str(kEstimateNames[std::size_t(s.time.estimate)]));
    if (!s.fault_fold.enabled && !s.lab.enabled) {
        w.section("[stages]");
        w.put("settle_time", num(s.stages.settle_time));
        w.put("settle_max_speed", num(s.stages.settle_max_speed));
        w.put("bond_at", str(kBondAtNames[std::size_t(s.stages.bond_at)]));
        w.put("bond_tolerance", num(s.stages.bond_tolerance));
        w.put("run_time", num(s.stages.run_time));
    }
    w.section("[neighbour]");
    w.put("skin", num(s.neighbour.skin));
    w.put("reorder_every", whole(s.neighbour.reorder_every));
    w.section("[guard]");
    w.put("max_speed", num(s.guard.max_speed));
    w.put("check_every", whole(s.guard.check_every));
    const GuardSpec& gd = s.guard;
    w.put("domain",
          gd.domain_x1 > gd.domain_x0 ? vec({gd.domain_x0, gd.domain_y0, gd.domain_x1, gd.domain_y1}) : str("none"));
    w.section("[output]");
    w.put("snapshot_every", num(s.output.snapshot_every));
    w.put("progress_every", num(s.output.progress_every));
    // written only when not the default, so the resolved configs of runs made before the key are unchanged
    if (s.output.thermo_every != OutputSpec{}.thermo_every) w.put("thermo_every", whole(s.output.thermo_every));
    if (s.fault_fold.enabled)
        w.put("checkpoint_every_slip", num(s.output.checkpoint_every_slip));
    else
        w.put("checkpoint_every_time", num(s.output.checkpoint_every_time));
    w.put("checkpoint_every_wall", num(s.output.checkpoint_every_wall));
    return w.text();
}

}  // namespace stratadem
