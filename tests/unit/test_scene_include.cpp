// Scene `include`: materials and pair rules from other files, merged before the scene's own, and the
// errors of a bad include (each naming the file, the key and the value).
#include "core/scene/scene_reader.hpp"
#include "tests/support/input_helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace stratadem;
using stratadem::testing::error_of;
namespace fs = std::filesystem;

namespace {

//! A scene with hex particles of `material`; `head` goes at the top (the include line).
std::string scene_text(const std::string& head, const std::string& own = "", const std::string& material = "rock")
{
    return head + "\n[scene]\nname = \"inc\"\n" + own +
           "\n[particles]\nsource = \"hex\"\n[particles.hex]\n"
           "rows = 2\ncols = 2\nradius = 0.01\nmaterial = \"" +
           material + "\"\n";
}

const std::string kCalibrated = R"([[material]]
name = "rock"
kn = 4.0e9
mu = 0.6

[[material]]
name = "clay"
kn = 1.0e9

[[pair_rule]]
a = "rock"
b = "clay"
mu = 0.2
)";

//! Expects `e` to contain every fragment.
void expect_all(const std::string& e, std::initializer_list<std::string> fragments)
{
    ASSERT_FALSE(e.empty()) << "no error";
    for (const auto& f : fragments) EXPECT_NE(e.find(f), std::string::npos) << "'" << f << "' missing in: " << e;
}

}  // namespace

TEST(SceneInclude, IncludedMaterialsComeBeforeTheScenesOwn)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("lab/calibrated.toml", kCalibrated);
    const SceneSpec s = read_scene(
        d.write("scene.toml", scene_text("include = [\"lab/calibrated.toml\"]", "[[material]]\nname = \"sand\"\n")));
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].name, "rock");
    EXPECT_EQ(s.materials[0].kn, 4e9);
    EXPECT_EQ(s.materials[0].mu, 0.6);
    EXPECT_EQ(s.materials[1].name, "clay");
    EXPECT_EQ(s.materials[2].name, "sand");
    ASSERT_EQ(s.pair_rules.size(), 1u);
    EXPECT_EQ(s.pair_rules[0].mu, 0.2);
    EXPECT_EQ(s.pair_rules[0].kn, 1e9);  // the softer of the two
}

TEST(SceneInclude, SceneMaterialAndPairRuleReplaceIncludedOnes)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("calibrated.toml", kCalibrated);
    const std::string own = "[[material]]\nname = \"clay\"\nkn = 5.0e8\n"
                            "[[pair_rule]]\na = \"clay\"\nb = \"rock\"\nmu = 0.3\n";
    const SceneSpec s = read_scene(d.write("scene.toml", scene_text("include = [\"calibrated.toml\"]", own)));
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].name, "clay");  // in the place of the included one
    EXPECT_EQ(s.materials[1].kn, 5e8);
    EXPECT_EQ(s.materials[1].mu, 0.0);  // the whole table is replaced, not merged key by key
    ASSERT_EQ(s.pair_rules.size(), 1u);
    EXPECT_EQ(s.pair_rules[0].a, "clay");
    EXPECT_EQ(s.pair_rules[0].mu, 0.3);
    EXPECT_EQ(s.pair_rules[0].kn, 5e8);
}

TEST(SceneInclude, SeveralFilesRelativeAndAbsolute)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("lib/rock.toml", "[[material]]\nname = \"rock\"\n");
    const std::string clay = d.write("lib/clay.toml", "[[material]]\nname = \"clay\"\n");
    const SceneSpec s = read_scene(
        d.write("scenes/deep/scene.toml", scene_text("include = [\"../../lib/rock.toml\", \"" + clay + "\"]")));
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "rock");
    EXPECT_EQ(s.materials[1].name, "clay");
}

TEST(SceneInclude, ResolvedTomlReadsBackWithoutTheInclude)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("calibrated.toml", kCalibrated);
    const SceneSpec s = read_scene(d.write("scene.toml", scene_text("include = [\"calibrated.toml\"]")));
    EXPECT_EQ(s.resolved_toml.find("\ninclude"), std::string::npos) << s.resolved_toml;
    EXPECT_NE(s.resolved_toml.find("# [[material]] and [[pair_rule]] merged from include = [\"" +
                                   (d.path / "calibrated.toml").string() + "\"]"),
              std::string::npos)
        << s.resolved_toml;
    fs::remove(d.path / "calibrated.toml");  // the copy must not need it
    const SceneSpec r = parse_scene(s.resolved_toml, (d.path / "elsewhere" / "resolved.toml").string());
    ASSERT_EQ(r.materials.size(), 2u);
    EXPECT_EQ(r.materials[0].kn, 4e9);
    ASSERT_EQ(r.pair_rules.size(), 1u);
    EXPECT_EQ(r.pair_rules[0].mu, 0.2);
    EXPECT_EQ(to_toml(r), to_toml(s));
}

TEST(SceneInclude, IncludeGivenBySet)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("calibrated.toml", kCalibrated);
    const SceneSpec s = read_scene(d.write("scene.toml", scene_text("", "[[material]]\nname = \"rock\"\n")),
                                   {"include=[\"calibrated.toml\"]"});
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].kn, 2e9);  // the scene's own rock replaced the calibrated one
}

TEST(SceneInclude, MissingOrDirectoryInclude)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    const std::string scene = d.write("scene.toml", scene_text("include = [\"no_such.toml\"]"));
    expect_all(error_of([&] { read_scene(scene); }),
               {scene + ":1", "key 'include'", "\"no_such.toml\"", "an existing TOML file", "does not exist"});
    fs::create_directories(d.path / "folder.toml");
    const std::string dir = d.write("dir.toml", scene_text("include = [\"folder.toml\"]"));
    expect_all(error_of([&] { read_scene(dir); }), {dir + ":1", "key 'include'", "\"folder.toml\"", "not a directory"});
    const std::string dev = d.write("dev.toml", scene_text("include = [\"/dev/null\"]"));
    expect_all(error_of([&] { read_scene(dev); }),
               {dev + ":1", "key 'include'", "\"/dev/null\"", "a regular TOML file"});
}

TEST(SceneInclude, IncludeOfTheWrongType)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    for (const char* v : {"\"calibrated.toml\"", "[1]", "[\"\"]", "{a = 1}"}) {
        const std::string scene = d.write("scene.toml", scene_text(std::string("include = ") + v));
        expect_all(error_of([&] { read_scene(scene); }),
                   {scene + ":1", "key 'include'", "an array of TOML file names"});
    }
}

TEST(SceneInclude, IncludedFileHoldsOnlyMaterialsAndPairRules)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    const std::string inc = d.write("inc.toml", "[[material]]\nname = \"rock\"\n[time]\ndt = 1e-6\n");
    const std::string scene = d.write("scene.toml", scene_text("include = [\"inc.toml\"]"));
    expect_all(error_of([&] { read_scene(scene); }),
               {inc + ":3", "key 'time'", "allowed in an included file: material, pair_rule"});
    d.write("inc.toml", "include = [\"other.toml\"]\n[[material]]\nname = \"rock\"\n");  // one level only
    expect_all(error_of([&] { read_scene(scene); }),
               {inc + ":1", "key 'include'", "no include in an included file (includes do not nest)"});
    d.write("inc.toml", "# nothing yet\n");
    expect_all(error_of([&] { read_scene(scene); }),
               {inc + ": key 'material' = (missing)", "at least one [[material]] or [[pair_rule]]"});
}

TEST(SceneInclude, ErrorsInAnIncludedFileNameThatFile)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    const std::string inc = d.write("inc.toml", "[[material]]\nname = \"rock\"\nkn = -1.0\n");
    const std::string scene = d.write("scene.toml", scene_text("include = [\"inc.toml\"]"));
    expect_all(error_of([&] { read_scene(scene); }),
               {inc + ":3", "key 'material[0].kn' = -1.0", "a number > 0 (N/m)", "(included by " + scene + ")"});
    d.write("inc.toml", "[[material]]\nname = \"rock\"\n[[pair_rule]]\na = \"rock\"\nb = \"slate\"\n");
    expect_all(error_of([&] { read_scene(scene); }), {inc + ":5", "key 'pair_rule[0].b' = \"slate\""});
    d.write("inc.toml", "[[material]\nname = \"rock\"\n");
    expect_all(error_of([&] { read_scene(scene); }), {inc + ":1:", "TOML syntax error"});
}

TEST(SceneInclude, NamesUniqueAcrossIncludedFiles)
{
    const stratadem::testing::TestFolder d("stratadem_include_");
    d.write("a.toml", "[[material]]\nname = \"rock\"\n");
    const std::string b = d.write("b.toml", "[[material]]\nname = \"rock\"\n");
    const std::string scene = d.write("scene.toml", scene_text("include = [\"a.toml\", \"b.toml\"]"));
    expect_all(error_of([&] { read_scene(scene); }), {b + ":2", "key 'material[0].name' = \"rock\"",
                                                      "not used by another [[material]] of the included files"});
    // within the scene itself a name is still unique, even when it replaces an included one
    const std::string twice =
        d.write("twice.toml",
                scene_text("include = [\"a.toml\"]", "[[material]]\nname = \"rock\"\n[[material]]\nname = \"rock\"\n"));
    expect_all(error_of([&] { read_scene(twice); }), {twice, "key 'material[1].name' = \"rock\""});
}
