#pragma once
//! \file scene_keys.hpp  One row per key of every scene table: its name, type, unit, default and how it is
//! read, checked and written back. A table's allow list, its read (defaults from the spec structs of
//! scene_spec.hpp, the one owner of each default), its range checks and the resolved-config writer all come
//! from its rows. The reader (scene_reader.cpp) keeps only what spans tables: which tables a scene may have,
//! arrays of tables, includes, name uniqueness, --set. tests/unit/test_scene_keys.cpp checks that
//! docs/scenes.md lists exactly these keys, with these types and defaults.
#include "core/spec/scene_spec.hpp"
#include "core/scene/toml_table.hpp"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

//! One key of the table whose typed form is S (TimeSpec for [time], FaultFoldSpec for [fault_fold], ...).
template <class S> struct SceneKey {
    std::string name;
    std::string type;          //!< as docs/scenes.md's Type column writes it: "number", "integer", "string", ...
    std::string unit;          //!< the SI unit named in error messages ("" when it has none)
    std::string default_text;  //!< as docs/scenes.md's Default column: a TOML literal, **required** or words
    //! Reads the key of `t` into `s` (its default when absent) and checks it; `scene` holds what was read
    //! before (materials, bodies, the other tables), for references and rules across keys.
    std::function<void(const Tab& t, S& s, const SceneSpec& scene)> read;
    //! The TOML literal of the key in the resolved config; nullopt: not written.
    std::function<std::optional<std::string>(const S& s, const SceneSpec& scene)> write;
};

//! The rows of the table typed S, in the order they are read and written (specialised in scene_keys.cpp).
template <class S> const std::vector<SceneKey<S>>& scene_keys();

//! Every row of `t` read into `s` in order, after refusing any key not in the rows or in `sub_tables`.
template <class S>
void read_keys(const Tab& t, S& s, const SceneSpec& scene, const std::vector<std::string>& sub_tables = {})
{
    std::vector<std::string> allowed;
    for (const SceneKey<S>& k : scene_keys<S>()) allowed.push_back(k.name);
    allowed.insert(allowed.end(), sub_tables.begin(), sub_tables.end());
    t.allow(allowed);
    for (const SceneKey<S>& k : scene_keys<S>()) k.read(t, s, scene);
}

//! (key, literal) of every row of `s` that is written, in order.
template <class S> std::vector<std::pair<std::string, std::string>> key_literals(const S& s, const SceneSpec& scene)
{
    std::vector<std::pair<std::string, std::string>> out;
    for (const SceneKey<S>& k : scene_keys<S>())
        if (auto v = k.write(s, scene)) out.emplace_back(k.name, *v);
    return out;
}

//! "pack", "hex" or "file": the sub-table of [particles] that holds the keys of the source.
const std::string& particle_source_name(ParticleSource s);

//! A row of docs/scenes.md: the table as its heading names it ("[time]", "[[material]]", "[particles.pack]").
struct SceneKeyDoc {
    std::string table, key, type, default_text;
};

//! Every row of every table, in the order of docs/scenes.md.
std::vector<SceneKeyDoc> scene_key_docs();

//! The `name` of each of `xs`.
template <class T> std::vector<std::string> names_of(const std::vector<T>& xs)
{
    std::vector<std::string> out;
    for (const auto& x : xs) out.push_back(x.name);
    return out;
}

}  // namespace stratadem
