// The key tables of docs/scenes.md against the rows of core/scene/scene_keys.cpp: the same keys in the same order,
// with the same types and defaults, and every row's resolved literal read back to the same value.
#include "core/scene/scene_keys.hpp"
#include "core/scene/scene_reader.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

using namespace stratadem;

namespace {

std::vector<std::string> cells_of(const std::string& line)
{
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line.substr(1));  // after the leading '|'
    while (std::getline(in, cell, '|')) {
        const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
        out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return out;
}

//! Every key row of docs/scenes.md's tables (a table under a heading naming `[table]` with a Key column).
std::vector<SceneKeyDoc> docs_rows(const std::string& path)
{
    std::ifstream in(path);
    EXPECT_TRUE(in) << "cannot read " << path;
    const std::regex heading(R"(^#+ .*?`(\[\[?[a-z_.]+\]?\]|include)`)");
    std::vector<SceneKeyDoc> rows;
    std::string line, table;
    std::vector<std::string> header;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, heading)) table = m[1], header.clear();
        if (line.empty() || line[0] != '|') {
            header.clear();  // a markdown table ends at the first line that is not a row
            continue;
        }
        const auto cells = cells_of(line);
        if (cells.size() > 1 && cells[0] == "Key") {
            header = cells;
            continue;
        }
        if (header.empty() || table.empty() || cells[0].rfind("`", 0) != 0) continue;
        std::map<std::string, std::string> row;
        for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
        rows.push_back({table, row["Key"].substr(1, row["Key"].size() - 2), row["Type"], row["Default"]});
    }
    return rows;
}

std::string unquoted(const std::string& s)
{
    return s.size() >= 2 && s.front() == '`' && s.back() == '`' ? s.substr(1, s.size() - 2) : s;
}

//! The numbers of "2.0e9" or "[0, 2e6]"; empty when the text is not a number or an array of numbers.
std::vector<double> numbers_of(const std::string& text)
{
    std::string t = text;
    if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
    std::vector<double> out;
    std::istringstream in(t);
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || std::string(end).find_first_not_of(' ') != std::string::npos) return {};
        out.push_back(v);
    }
    return out;
}

//! Defaults agree as numbers when both are numbers ("2.0e9" is "2e+09"), else as text.
bool same_default(const std::string& docs, const std::string& row)
{
    const std::string a = unquoted(docs), b = unquoted(row);
    const auto x = numbers_of(a), y = numbers_of(b);
    if (!x.empty() || !y.empty()) return x == y;
    return a == b;
}

}  // namespace

TEST(SceneKeys, DocsListEveryKeyWithItsTypeAndDefault)
{
    std::vector<SceneKeyDoc> docs;
    for (const SceneKeyDoc& d : docs_rows(std::string(STRATADEM_SOURCE_DIR) + "/docs/scenes.md"))
        if (d.table != "include") docs.push_back(d);  // the top-level include list is the reader's (read_includes)
    const std::vector<SceneKeyDoc> rows = scene_key_docs();
    ASSERT_EQ(docs.size(), rows.size()) << "docs/scenes.md lists " << docs.size() << " keys, the rows "
                                        << rows.size();
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const SceneKeyDoc &d = docs[i], &r = rows[i];
        EXPECT_EQ(d.table + " " + d.key, r.table + " " + r.key) << "row " << i;
        EXPECT_EQ(d.type, r.type) << r.table << " " << r.key;
        EXPECT_TRUE(same_default(d.default_text, r.default_text))
            << r.table << " " << r.key << ": docs say " << d.default_text << ", the row " << r.default_text;
    }
}

TEST(SceneKeys, TheDocsParserSeesAChangedDefault)
{
    // the comparison itself: what the test above would miss if it were too lenient
    EXPECT_TRUE(same_default("`2.0e9`", "2e+09"));
    EXPECT_TRUE(same_default("`[0, 2e6]`", "[0.0, 2000000.0]"));
    EXPECT_FALSE(same_default("`0.35`", "0.36"));
    EXPECT_FALSE(same_default("`\"coarse\"`", "\"paper\""));
    EXPECT_FALSE(same_default("**required**", "0.0"));
    EXPECT_TRUE(same_default("**required**", "**required**"));
}

TEST(SceneKeys, EveryTableRefusesAKeyWithoutARowAndNamesTheAllowedOnes)
{
    const std::string scene = "[scene]\nname = \"k\"\n[[material]]\nname = \"m\"\n"
                              "[particles]\nsource = \"hex\"\n[particles.hex]\nrows = 2\ncols = 2\nradius = 1.0\n"
                              "material = \"m\"\n[time]\ndt = 0.001\nsettle = 3\n";
    try {
        parse_scene(scene, "k.toml");
        FAIL() << "an unknown key was accepted";
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("time.settle"), std::string::npos) << what;
        EXPECT_NE(what.find("dt, safety, min_coordination, estimate"), std::string::npos) << what;
    }
}

TEST(SceneKeys, DefaultsComeFromTheSpecStructs)
{
    // the row's default is the spec's own initialiser: change one and the docs test above fails
    const SceneSpec s = parse_scene("[scene]\nname = \"d\"\n[[material]]\nname = \"m\"\n[fault_fold]\ncover = \"m\"\n"
                                    "growth = \"none\"\n",
                                    "d.toml");
    const FaultFoldSpec d;
    EXPECT_EQ(s.fault_fold.slip_rate, d.slip_rate);
    EXPECT_EQ(s.fault_fold.deposit_settle_time, d.deposit_settle_time);
    EXPECT_EQ(s.time.safety, TimeSpec{}.safety);
    for (const SceneKeyDoc& r : scene_key_docs())
        if (r.table == "[fault_fold]" && r.key == "slip_rate") {
            EXPECT_TRUE(same_default(r.default_text, "0.25"));
        }
}
