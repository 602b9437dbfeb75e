//! \file scene_reader.cpp  Scene TOML reader: what spans tables (which tables a scene may have, arrays of
//! tables, includes, unique names, --set overrides) and the resolved-config writer. Each table's keys are
//! rows in scene_keys.cpp.
#include "core/scene/scene_reader.hpp"

#include "core/scene/scene_keys.hpp"
#include "core/scene/toml_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

//! Refuses `name` if it is already one of `names`.
void require_unique(const Tab& t, std::string_view k, const std::string& name, const std::vector<std::string>& names,
                    const std::string& what)
{
    if (std::find(names.begin(), names.end(), name) != names.end()) t.fail(k, "a name not used by another " + what);
}

// ---- the sections of a scene --------------------------------------------------------------------------

//! One [[material]] table; its name must not be one of `taken` (`what` names where those come from).
MaterialSpec read_material(const Tab& t, const SceneSpec& s, const std::vector<std::string>& taken,
                           const std::string& what)
{
    MaterialSpec m;
    read_keys(t, m, s);
    require_unique(t, "name", m.name, taken, what);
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
                s.materials.push_back(
                    read_material(t, s, names_of(s.materials), "[[material]] of the included files"));
        });
    const std::size_t n_included = s.materials.size();
    std::vector<std::string> own;
    for (const Tab& t : root.tables("material")) {
        const MaterialSpec m = read_material(t, s, own, "[[material]]");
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
    PairRuleSpec p;
    read_keys(t, p, s);
    for (const auto& q : taken)
        if (same_pair(p, q)) t.fail("b", "a pair of materials without another [[pair_rule]]");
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
    read_keys(t, s.particles, s, {"pack", "hex", "file"});
    const Tab sub = t.table(particle_source_name(s.particles.source));
    if (s.particles.source == ParticleSource::pack)
        read_keys(sub, s.particles.pack, s);
    else if (s.particles.source == ParticleSource::hex)
        read_keys(sub, s.particles.hex, s);
    else
        read_keys(sub, s.particles.file, s);
}

void read_bodies(const Tab& root, SceneSpec& s)
{
    for (const Tab& t : root.tables("body")) {
        BodySpec b;
        read_keys(t, b, s);
        require_unique(t, "name", b.name, names_of(s.bodies), "[[body]]");
        s.bodies.push_back(b);
    }
    for (const Tab& t : root.tables("wall")) {
        WallSpec w;
        read_keys(t, w, s);
        require_unique(t, "name", w.name, names_of(s.walls), "[[wall]]");
        s.walls.push_back(w);
    }
    for (const Tab& t : root.tables("kinematic")) {
        KinematicSpec k;
        read_keys(t, k, s);
        s.kinematic.push_back(k);
    }
}

void read_run(const Tab& root, SceneSpec& s)
{
    read_keys(root.table("time"), s.time, s);
    read_keys(root.table("stages"), s.stages, s);
    read_keys(root.table("neighbour"), s.neighbour, s);
    read_keys(root.table("guard"), s.guard, s);
    read_keys(root.table("output"), s.output, s);
}

void read_fault_fold(const Tab& root, SceneSpec& s)
{
    if (!root.has("fault_fold")) return;
    for (const char* k : {"particles", "body", "wall", "kinematic", "stages"})
        if (root.has(k))
            root.fail(k, std::string("no [") + k + "] in a [fault_fold] scene (the fault-fold builder makes it)");
    s.fault_fold.enabled = true;
    read_keys(root.table("fault_fold"), s.fault_fold, s);
}

//! [lab]: the virtual rock laboratory (core/spec/lab_spec.hpp). A lab scene has no particles or bodies
//! of its own: `stratadem lab` cuts the sample and builds the platens.
void read_lab(const Tab& root, SceneSpec& s)
{
    if (!root.has("lab")) return;
    for (const char* k : {"particles", "body", "wall", "kinematic", "stages", "fault_fold"})
        if (root.has(k)) root.fail(k, std::string("no [") + k + "] in a [lab] scene (the lab builds its own sample)");
    s.lab.enabled = true;
    read_keys(root.table("lab"), s.lab, s);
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

//! Every written key of `x` (a table typed S) under `header`.
template <class S> void put_keys(Writer& w, const std::string& header, const S& x, const SceneSpec& scene)
{
    w.section(header);
    for (const auto& [key, literal] : key_literals(x, scene)) w.put(key.c_str(), literal);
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
    read_keys(top.table("scene"), s, s);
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
    put_keys(w, "# stratadem scene, resolved: every key written, SI units\n[scene]", s, s);
    for (const auto& m : s.materials) put_keys(w, "[[material]]", m, s);
    for (const auto& p : s.pair_rules) put_keys(w, "[[pair_rule]]", p, s);
    if (s.fault_fold.enabled) put_keys(w, "[fault_fold]", s.fault_fold, s);
    if (s.lab.enabled) put_keys(w, "[lab]", s.lab, s);
    if (!s.fault_fold.enabled && !s.lab.enabled) {
        put_keys(w, "[particles]", s.particles, s);
        const std::string header = "[particles." + particle_source_name(s.particles.source) + "]";
        if (s.particles.source == ParticleSource::pack)
            put_keys(w, header, s.particles.pack, s);
        else if (s.particles.source == ParticleSource::hex)
            put_keys(w, header, s.particles.hex, s);
        else
            put_keys(w, header, s.particles.file, s);
    }
    for (const auto& b : s.bodies) put_keys(w, "[[body]]", b, s);
    for (const auto& x : s.walls) put_keys(w, "[[wall]]", x, s);
    for (const auto& k : s.kinematic) put_keys(w, "[[kinematic]]", k, s);
    put_keys(w, "[time]", s.time, s);
    if (!s.fault_fold.enabled && !s.lab.enabled) put_keys(w, "[stages]", s.stages, s);
    put_keys(w, "[neighbour]", s.neighbour, s);
    put_keys(w, "[guard]", s.guard, s);
    put_keys(w, "[output]", s.output, s);
    return w.text();
}

}  // namespace stratadem
