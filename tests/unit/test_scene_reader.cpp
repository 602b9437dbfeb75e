// Scene TOML reader: defaults, overrides, round trip, and one test per malformed file in tests/data/bad.
#include "core/scene/scene_reader.hpp"
#include "tests/support/input_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

using namespace stratadem;
using stratadem::testing::error_of;
using TempDir = stratadem::testing::TestFolder;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(STRATADEM_SOURCE_DIR) + "/tests/data/";

//! A minimal valid scene; tests append to it.
const std::string kMinimal = R"(
[scene]
name = "minimal"
[[material]]
name = "sand"
[particles]
source = "hex"
[particles.hex]
rows = 2
cols = 3
radius = 0.01
material = "sand"
)";

auto tie_vec(const Vec2& v)
{
    return std::tie(v.x, v.y);
}

//! Every field of two specs, except source_file and resolved_toml.
void expect_same(const SceneSpec& a, const SceneSpec& b)
{
    EXPECT_EQ(std::tie(a.name, a.seed, a.damping, a.cohesion), std::tie(b.name, b.seed, b.damping, b.cohesion));
    EXPECT_EQ(tie_vec(a.gravity), tie_vec(b.gravity));
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (std::size_t i = 0; i < a.materials.size(); ++i) {
        const auto &m = a.materials[i], &n = b.materials[i];
        EXPECT_EQ(std::tie(m.name, m.density, m.kn, m.ks, m.mu, m.c0, m.eps_b, m.bond),
                  std::tie(n.name, n.density, n.kn, n.ks, n.mu, n.c0, n.eps_b, n.bond));
    }
    ASSERT_EQ(a.pair_rules.size(), b.pair_rules.size());
    for (std::size_t i = 0; i < a.pair_rules.size(); ++i) {
        const auto &p = a.pair_rules[i], &q = b.pair_rules[i];
        EXPECT_EQ(std::tie(p.a, p.b, p.kn, p.ks, p.mu, p.c0, p.eps_b, p.bond, p.within_layer),
                  std::tie(q.a, q.b, q.kn, q.ks, q.mu, q.c0, q.eps_b, q.bond, q.within_layer));
    }
    const auto &pa = a.particles, &pb = b.particles;
    EXPECT_EQ(pa.source, pb.source);
    EXPECT_EQ(std::tie(pa.pack.x0, pa.pack.y0, pa.pack.x1, pa.pack.y1, pa.pack.radius_min, pa.pack.radius_max,
                       pa.pack.radius_classes, pa.pack.layer_thickness, pa.pack.material),
              std::tie(pb.pack.x0, pb.pack.y0, pb.pack.x1, pb.pack.y1, pb.pack.radius_min, pb.pack.radius_max,
                       pb.pack.radius_classes, pb.pack.layer_thickness, pb.pack.material));
    EXPECT_EQ(std::tie(pa.hex.rows, pa.hex.cols, pa.hex.radius, pa.hex.material),
              std::tie(pb.hex.rows, pb.hex.cols, pb.hex.radius, pb.hex.material));
    EXPECT_EQ(tie_vec(pa.hex.origin), tie_vec(pb.hex.origin));
    EXPECT_EQ(std::tie(pa.file.path, pa.file.material), std::tie(pb.file.path, pb.file.material));
    ASSERT_EQ(a.bodies.size(), b.bodies.size());
    for (std::size_t i = 0; i < a.bodies.size(); ++i) {
        EXPECT_EQ(a.bodies[i].name, b.bodies[i].name);
        EXPECT_EQ(tie_vec(a.bodies[i].velocity), tie_vec(b.bodies[i].velocity));
    }
    ASSERT_EQ(a.walls.size(), b.walls.size());
    for (std::size_t i = 0; i < a.walls.size(); ++i) {
        const auto &v = a.walls[i], &w = b.walls[i];
        EXPECT_EQ(std::tie(v.name, v.kn, v.body), std::tie(w.name, w.kn, w.body));
        EXPECT_EQ(tie_vec(v.from), tie_vec(w.from));
        EXPECT_EQ(tie_vec(v.to), tie_vec(w.to));
    }
    ASSERT_EQ(a.kinematic.size(), b.kinematic.size());
    for (std::size_t i = 0; i < a.kinematic.size(); ++i) {
        const auto &k = a.kinematic[i], &l = b.kinematic[i];
        EXPECT_EQ(std::tie(k.body, k.x0, k.y0, k.x1, k.y1), std::tie(l.body, l.x0, l.y0, l.x1, l.y1));
    }
    EXPECT_EQ(std::tie(a.time.dt_auto, a.time.dt, a.time.safety, a.time.min_coordination, a.time.estimate),
              std::tie(b.time.dt_auto, b.time.dt, b.time.safety, b.time.min_coordination, b.time.estimate));
    const auto &s = a.stages, &t = b.stages;
    EXPECT_EQ(std::tie(s.settle_time, s.settle_max_speed, s.bond_at, s.bond_tolerance, s.run_time),
              std::tie(t.settle_time, t.settle_max_speed, t.bond_at, t.bond_tolerance, t.run_time));
    EXPECT_EQ(std::tie(a.neighbour.skin, a.neighbour.reorder_every, a.guard.max_speed, a.guard.check_every,
                       a.output.snapshot_every, a.output.progress_every),
              std::tie(b.neighbour.skin, b.neighbour.reorder_every, b.guard.max_speed, b.guard.check_every,
                       b.output.snapshot_every, b.output.progress_every));
}

}  // namespace

TEST(SceneReader, GoodSceneReads)
{
    const SceneSpec s = read_scene(kData + "good_scene.toml");
    EXPECT_EQ(s.name, "good");
    EXPECT_EQ(s.seed, 7u);
    EXPECT_EQ(s.cohesion, CohesionMode::spring);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].bond, BondRule::within_layer);
    EXPECT_EQ(s.materials[1].c0, 1e3);
    ASSERT_EQ(s.pair_rules.size(), 1u);
    EXPECT_EQ(s.pair_rules[0].kn, 1e9);  // the softer of the two materials
    EXPECT_EQ(s.pair_rules[0].mu, 0.1);
    EXPECT_EQ(s.particles.source, ParticleSource::pack);
    EXPECT_EQ(s.particles.pack.x1, 1.0);
    EXPECT_EQ(s.particles.pack.material, "shale");
    ASSERT_EQ(s.walls.size(), 2u);
    EXPECT_EQ(s.walls[1].body, "piston");
    ASSERT_EQ(s.kinematic.size(), 1u);
    EXPECT_EQ(s.kinematic[0].x1, 0.02);
    EXPECT_EQ(s.bodies[0].velocity.x, 0.01);
    EXPECT_EQ(s.stages.bond_at, BondAt::after_settle);
    EXPECT_EQ(s.stages.run_time, 2.0);
    EXPECT_EQ(s.source_file, kData + "good_scene.toml");
    EXPECT_FALSE(s.resolved_toml.empty());
}

TEST(SceneReader, DefaultsFilled)
{
    const SceneSpec s = parse_scene(kMinimal, "minimal.toml");
    EXPECT_EQ(s.seed, 1u);
    EXPECT_EQ(s.gravity.x, 0.0);
    EXPECT_EQ(s.gravity.y, -9.81);
    EXPECT_EQ(s.damping, 0.5);
    EXPECT_EQ(s.cohesion, CohesionMode::cap);
    const MaterialSpec& m = s.materials[0];
    EXPECT_EQ(m.density, 2500.0);
    EXPECT_EQ(m.kn, 2e9);
    EXPECT_EQ(std::tie(m.ks, m.mu, m.c0), std::make_tuple(0.0, 0.0, 0.0));
    EXPECT_EQ(m.eps_b, 0.01);
    EXPECT_EQ(m.bond, BondRule::none);
    EXPECT_EQ(s.particles.hex.origin.x, 0.0);
    EXPECT_TRUE(s.time.dt_auto);
    EXPECT_EQ(s.time.safety, 0.35);
    EXPECT_EQ(s.time.min_coordination, 6);
    EXPECT_EQ(s.time.estimate, StepEstimate::global);  // the documented ensembles' estimate
    EXPECT_EQ(parse_scene(kMinimal, "minimal.toml", {"time.estimate=local"}).time.estimate, StepEstimate::local);
    EXPECT_EQ(s.stages.settle_time, 0.0);
    EXPECT_EQ(s.stages.bond_at, BondAt::start);
    EXPECT_EQ(s.neighbour.skin, 0.0);
    EXPECT_EQ(s.neighbour.reorder_every, 10);
    EXPECT_EQ(s.guard.max_speed, 1000.0);
    EXPECT_EQ(s.guard.check_every, 100);
    EXPECT_EQ(s.output.snapshot_every, 0.0);
    EXPECT_EQ(s.output.progress_every, 2.0);
    // every default is written out in the resolved configuration
    for (const char* key : {"damping = 0.5", "eps_b = 0.01", "safety = 0.35", "reorder_every = 10",
                            "max_speed = 1000.0", "progress_every = 2.0", "dt = \"auto\""})
        EXPECT_NE(s.resolved_toml.find(key), std::string::npos) << key << "\n" << s.resolved_toml;
}

TEST(SceneReader, IntegerAcceptedForFloat)
{
    const SceneSpec s = parse_scene(kMinimal + "[time]\ndt = 1\n[guard]\nmax_speed = 50\n", "int.toml");
    EXPECT_FALSE(s.time.dt_auto);
    EXPECT_EQ(s.time.dt, 1.0);
    EXPECT_EQ(s.guard.max_speed, 50.0);
    const SceneSpec g = read_scene(kData + "good_scene.toml");
    EXPECT_EQ(g.materials[0].density, 2600.0);
    EXPECT_EQ(g.gravity.x, 0.0);
}

TEST(SceneReader, OverridesApplied)
{
    const SceneSpec s = read_scene(kData + "good_scene.toml",
                                   {"time.dt=1e-6", "material[1].kn=5e9", "material.0.mu = 0.5",
                                    "scene.name=renamed run", "scene.gravity[1]=-1", "stages.run_time=3",
                                    "guard.check_every=7", "pair_rule[0].bond=true", "particles.pack.material=sand"});
    EXPECT_FALSE(s.time.dt_auto);
    EXPECT_EQ(s.time.dt, 1e-6);
    EXPECT_EQ(s.materials[1].kn, 5e9);
    EXPECT_EQ(s.materials[0].mu, 0.5);
    EXPECT_EQ(s.name, "renamed run");  // not TOML, so taken as a string
    EXPECT_EQ(s.gravity.y, -1.0);
    EXPECT_EQ(s.stages.run_time, 3.0);
    EXPECT_EQ(s.guard.check_every, 7);
    EXPECT_TRUE(s.pair_rules[0].bond);
    EXPECT_EQ(s.particles.pack.material, "sand");
    // a new table may be created by an override
    const SceneSpec n = parse_scene(kMinimal, "minimal.toml", {"neighbour.skin=0.001"});
    EXPECT_EQ(n.neighbour.skin, 0.001);
}

TEST(SceneReader, OverrideErrors)
{
    const std::string good = kData + "good_scene.toml";
    std::string e = error_of([&] { read_scene(good, {"time.dtt=1"}); });
    EXPECT_NE(e.find("'time.dtt'"), std::string::npos) << e;
    EXPECT_NE(e.find("allowed here: dt, safety, min_coordination"), std::string::npos) << e;
    e = error_of([&] { read_scene(good, {"material[5].kn=1"}); });
    EXPECT_NE(e.find("material[5]"), std::string::npos) << e;
    e = error_of([&] { read_scene(good, {"time.dt"}); });
    EXPECT_NE(e.find("key=value"), std::string::npos) << e;
    e = error_of([&] { read_scene(good, {"time..dt=1"}); });
    EXPECT_NE(e.find("time..dt"), std::string::npos) << e;
    e = error_of([&] { read_scene(good, {"time.dt=-5"}); });
    EXPECT_NE(e.find("'time.dt' = -5"), std::string::npos) << e;
    e = error_of([&] { read_scene(good, {"time.safety.x=1"}); });
    EXPECT_NE(e.find("'time.safety' = 0.3"), std::string::npos) << e;
}

TEST(SceneReader, SeedArgumentOverridesScene)
{
    EXPECT_EQ(read_scene(kData + "good_scene.toml", {}, 42).seed, 42u);
    EXPECT_EQ(read_scene(kData + "good_scene.toml", {"scene.seed=9"}).seed, 9u);
    const std::string e = error_of([&] { read_scene(kData + "good_scene.toml", {}, ~std::uint64_t(0)); });
    EXPECT_NE(e.find("scene.seed"), std::string::npos) << e;
}

TEST(SceneReader, RoundTripGivesEqualSpec)
{
    const SceneSpec a = read_scene(kData + "good_scene.toml", {"time.dt=3.3e-7", "neighbour.skin=0.1"});
    const SceneSpec b = parse_scene(a.resolved_toml, "resolved.toml");
    expect_same(a, b);
    EXPECT_EQ(to_toml(b), a.resolved_toml);
    const SceneSpec h = parse_scene(kMinimal, "minimal.toml");
    expect_same(h, parse_scene(to_toml(h), "resolved.toml"));
    // the default estimate is not written (resolved configs of earlier runs stay byte-identical); "local" is
    EXPECT_EQ(to_toml(h).find("estimate"), std::string::npos);
    const SceneSpec l = parse_scene(kMinimal, "minimal.toml", {"time.estimate=local"});
    EXPECT_NE(to_toml(l).find("estimate = \"local\""), std::string::npos);
    expect_same(l, parse_scene(to_toml(l), "resolved.toml"));
}

TEST(SceneReader, FileSourceResolvedAgainstSceneFolder)
{
    TempDir dir;
    dir.write("p.csv", "x,y,r\n0,0,0.01\n");
    const std::string scene = dir.write("scene.toml", R"(
[scene]
name = "from file"
[[material]]
name = "sand"
[particles]
source = "file"
[particles.file]
path = "p.csv"
)");
    const SceneSpec s = read_scene(scene);
    EXPECT_EQ(fs::path(s.particles.file.path), fs::absolute(dir.path / "p.csv").lexically_normal());
    EXPECT_EQ(s.particles.file.material, "");
    // the resolved configuration holds the absolute path, so it reads back from anywhere
    const std::string copy = dir.write("elsewhere.toml", s.resolved_toml);
    fs::create_directories(dir.path / "sub");
    fs::rename(copy, dir.path / "sub" / "elsewhere.toml");
    expect_same(s, read_scene((dir.path / "sub" / "elsewhere.toml").string()));
}

TEST(SceneReader, SceneFileErrors)
{
    std::string e = error_of([] { read_scene(kData + "no_such_scene.toml"); });
    EXPECT_NE(e.find("no_such_scene.toml"), std::string::npos) << e;
    e = error_of([] { read_scene(kData + "bad"); });
    EXPECT_NE(e.find("directory"), std::string::npos) << e;
}

TEST(SceneReader, SyntaxErrorNamesLineAndColumn)
{
    const std::string e = error_of([] { read_scene(kData + "bad/syntax_error.toml"); });
    EXPECT_NE(e.find("syntax_error.toml:9:"), std::string::npos) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

// toml++ 3.3 classifies a non-ASCII character met while skipping whitespace with undefined behaviour
// (found by tests/fuzz): the reader refuses those places first, and keeps non-ASCII text in strings and comments.
TEST(SceneReader, NonAsciiOutsideStringsRefusedBeforeToml)
{
    std::string e = error_of([] { parse_scene("\xcc\xaa", "u.toml"); });
    EXPECT_NE(e.find("u.toml:1:1: TOML syntax error: a non-ASCII character outside strings"), std::string::npos) << e;
    e = error_of([] { parse_scene(kMinimal + "[time]\ndt = [0,\xd1\xa2]\n", "u.toml"); });
    EXPECT_NE(e.find("u.toml:14:9: TOML syntax error"), std::string::npos) << e;
    e = error_of([] { parse_scene("s = \"\"\"\\\n  \xc2\xa7\"\"\"\n" + kMinimal, "u.toml"); });
    EXPECT_NE(e.find("u.toml:2:3: TOML syntax error"), std::string::npos) << e;
    e = error_of([] { parse_scene("x = 0x7f&ff\"a\xef\xbb\xbe\"\n" + kMinimal, "u.toml"); });  // a word toml++ scans
    EXPECT_NE(e.find("u.toml:1:14: TOML syntax error"), std::string::npos) << e;
    e = error_of([] { parse_scene("s = \"\"\"\\\xc3\xa9\"\"\"\n" + kMinimal, "u.toml"); });
    EXPECT_NE(e.find("u.toml:1:9: TOML syntax error"), std::string::npos) << e;
    const std::string ok =
        "# d\xc3\xa9p\xc3\xb4t\n" + kMinimal +
        "[[body]]\nname = \"d\xc3\xa9p\xc3\xb4t\\\"\"\n"
        "[[wall]]\nname = '''\xc3\xa9'''''\nfrom = [0, 0]\nto = [1, 0]\nbody = 'd\xc3\xa9p\xc3\xb4t\"'\n";
    const SceneSpec s = parse_scene(ok, "u.toml");
    EXPECT_EQ(s.bodies.at(0).name, "d\xc3\xa9p\xc3\xb4t\"");
    EXPECT_EQ(s.walls.at(0).name, "\xc3\xa9''");
    EXPECT_EQ(parse_scene(kMinimal, "u.toml", {"scene.name=d\xc3\xa9p\xc3\xb4t"}).name, "d\xc3\xa9p\xc3\xb4t");
}

// ---- one case per malformed scene file ----------------------------------------------------------------

struct BadScene {
    const char* file;   // under tests/data/bad
    const char* key;    // the dotted key the message must name
    const char* value;  // ... and the offending value
};

const BadScene kBadScenes[] = {
    {"wrong_type.toml", "material[0].kn", "\"stiff\""},
    {"unknown_key.toml", "time.dtt", "0.001"},
    {"unknown_table.toml", "outptu", "{snapshot_every = 1}"},
    {"negative_radius.toml", "particles.pack.radius_min", "-0.001"},
    {"dt_negative.toml", "time.dt", "-0.001"},
    {"dt_zero.toml", "time.dt", "0"},
    {"missing_particle_file.toml", "particles.file.path", "\"no_such_particles.csv\""},
    {"directory_as_file.toml", "particles.file.path", "\".\""},
    {"hex_without_table.toml", "particles.hex", "(missing)"},
    {"radius_min_above_max.toml", "particles.pack.radius_min", "0.03"},
    {"empty_box.toml", "particles.pack.box", "[1.5, 0, 0.5, 1]"},
    {"wall_zero_length.toml", "wall[0].to", "[0.0, 0.0]"},
    {"wall_unknown_body.toml", "wall[0].body", "\"piston\""},
    {"kinematic_unknown_body.toml", "kinematic[0].body", "\"ram\""},
    {"bond_after_no_settle.toml", "stages.bond_at", "\"after_settle\""},
    {"undefined_material.toml", "particles.pack.material", "\"clay\""},
    {"duplicate_material.toml", "material[1].name", "\"sand\""},
    {"missing_name.toml", "scene.name", "(missing)"},
    {"nan_damping.toml", "scene.damping", "nan"},
    {"safety_above_one.toml", "time.safety", "1.5"},
    {"unknown_estimate.toml", "time.estimate", "\"fast\""},
    {"pair_rule_same_material.toml", "pair_rule[0].b", "\"sand\""},
    {"float_for_integer.toml", "particles.hex.rows", "2.5"},
    {"unknown_cohesion.toml", "scene.cohesion", "\"glue\""},
    {"no_material.toml", "material", "(missing)"},
    {"empty.toml", "scene", "(empty file)"},
    {"zero_radius.toml", "particles.hex.radius", "0"},
    {"rows_zero.toml", "particles.hex.rows", "0"},
    {"negative_seed.toml", "scene.seed", "-1"},
    {"gravity_string.toml", "scene.gravity", "\"down\""},
    {"dip_out_of_range.toml", "fault_fold.dip", "95.0"},
    {"pack_narrower_than_disc.toml", "particles.pack.box", "[0.0, 0.0, 0.03, 1.0]"},
    {"too_many_particles.toml", "particles.pack.radius_min", "0.001"},
    {"within_layer_without_bond.toml", "pair_rule[0].within_layer", "true"},
    {"fault_fold_with_particles.toml", "particles", "{hex = "},
    {"missing_include.toml", "include", "\"include/no_such_materials.toml\""},
    {"include_directory.toml", "include", "\"include\""},
    {"include_bad_key.toml", "time", "{dt = 1e-06}"},             // names include/with_time.toml, included by ...
    {"include_bad_value.toml", "material[0].kn", "-2e+09"},       // names include/negative_kn.toml, included by ...
    {"include_self.toml", "include", "[\"include_self.toml\"]"},  // "an include cycle"
    {"include_cycle.toml", "include", "[\"../include_cycle.toml\"]"},  // names include/cycle_back.toml
    {"fault_fold_slip_huge.toml", "fault_fold.slip", "1e+09"},
    {"fault_fold_basement_huge.toml", "fault_fold.slip", "9000.0"},
    {"lab_sample_huge.toml", "lab.width_diameters", "1e+05"},
};

class SceneReaderBad : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneReaderBad, MessageNamesFileKeyAndValue)
{
    const BadScene& c = GetParam();
    const std::string e = error_of([&] { read_scene(kData + "bad/" + c.file); });
    ASSERT_FALSE(e.empty()) << c.file << " was accepted";
    EXPECT_NE(e.find(c.file), std::string::npos) << e;
    EXPECT_NE(e.find(std::string("key '") + c.key + "'"), std::string::npos) << e;
    EXPECT_NE(e.find(std::string(" = ") + c.value), std::string::npos) << e;
    EXPECT_NE(e.find("expected"), std::string::npos) << e;
    if (std::string(c.file) == "include_self.toml" || std::string(c.file) == "include_cycle.toml") {
        EXPECT_NE(e.find("an include cycle"), std::string::npos) << e;
    }
}

INSTANTIATE_TEST_SUITE_P(SceneReader, SceneReaderBad, ::testing::ValuesIn(kBadScenes),
                         [](const ::testing::TestParamInfo<BadScene>& info) {
                             const std::string f = info.param.file;
                             return f.substr(0, f.find('.'));
                         });

TEST(SceneReader, EveryBadSceneFileHasACase)
{
    for (const auto& e : fs::directory_iterator(kData + "bad")) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".toml" || name == "syntax_error.toml") continue;  // that one: above
        if (name == "tiny_radius.toml") continue;  // read fine, refused when built: tests/scenes/test_cli_bad_input.cpp
        EXPECT_TRUE(std::any_of(std::begin(kBadScenes), std::end(kBadScenes),
                                [&](const BadScene& c) { return name == c.file; }))
            << name << " has no case in kBadScenes";
    }
}
