#pragma once
//! \file toml_table.hpp  Typed, range-checked reading of TOML tables with messages that name the file, the
//! dotted key, the value and what was expected (ConfigError); TOML literals that read back exactly; parsing.
//! Host-only, used by the scene reader (core/scene/scene_reader.cpp, core/scene/scene_keys.cpp).
#include "core/spec/config_error.hpp"
#include "core/geometry/vec2.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stratadem {

inline constexpr std::int64_t kTomlIntMax = std::numeric_limits<int>::max();

// ---- literals: used both in error messages and by the resolved-config writer ------------------------

std::string exact(double v, int first);  //!< `v` with the fewest digits from `first` on that read back exactly
std::string num(double v);               //!< a TOML float literal that reads back to exactly `v`
std::string str(const std::string& s);   //!< a TOML basic string
std::string vec(std::initializer_list<double> xs);  //!< a TOML array of float literals
std::string join(const std::vector<std::string>& xs, const std::string& sep = ", ");
std::string show(const toml::node& n);                             //!< one-line text of a value, for messages
std::string where(const std::string& file, const toml::node* n);  //!< "file:line", or "file"
[[noreturn]] void fail_at(const std::string& file, const std::string& key, const toml::node* n,
                          const std::string& expected);

// ---- files -----------------------------------------------------------------------------------------------

//! `path` (the value `n` at `key` in `file`) made absolute, relative to the folder of `file`; it must name
//! an existing regular file, a `what` ("file", "TOML file").
std::string resolve_file(const std::string& file, const std::string& key, const toml::node* n, const std::string& path,
                         const std::string& what);
std::string read_text(const std::string& path, const std::string& what);  //!< the whole file, a `what`
std::size_t unsafe_for_toml(const std::string& t);  //!< offset of a byte toml++ 3.3 misreads, or npos
toml::table parse_toml(const std::string& text, const std::string& name);  //!< `name` stands for the file

// ---- typed, range-checked access to one TOML table ----------------------------------------------------

//! What a number must satisfy; kBoundText says it in words.
enum class Bound { finite, non_negative, positive, fraction };
inline const char* const kBoundText[] = {"a finite number", "a number >= 0", "a number > 0", "a number in (0, 1]"};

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
                         std::int64_t max = kTomlIntMax) const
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

//! Refuses `name` (at key k of t) unless it is one of `names` (a `what`, e.g. "[[material]]").
inline void require_name(const Tab& t, std::string_view k, const std::string& name,
                         const std::vector<std::string>& names, const std::string& what)
{
    if (std::find(names.begin(), names.end(), name) == names.end())
        t.fail(k, "the name of a defined " + what + " (" + (names.empty() ? "none defined" : join(names)) + ")");
}

}  // namespace stratadem
