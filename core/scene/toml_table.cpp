//! \file toml_table.cpp  TOML literals, messages and parsing for the scene reader.
#include "core/scene/toml_table.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stratadem {

namespace fs = std::filesystem;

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

std::string join(const std::vector<std::string>& xs, const std::string& sep)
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

}  // namespace stratadem
