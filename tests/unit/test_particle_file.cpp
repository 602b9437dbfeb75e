// Particle CSV reader: columns in any order, materials by name or index, and every malformed file.
#include "core/scene/particle_file.hpp"
#include "tests/support/input_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace stratadem;
using stratadem::testing::error_of;
namespace fs = std::filesystem;

namespace {

const std::string kBad = std::string(STRATADEM_SOURCE_DIR) + "/tests/data/bad/";
const std::vector<std::string> kMaterials{"sand", "shale"};

}  // namespace

TEST(ParticleFile, ColumnsInAnyOrderWithCommentsAndBlankLines)
{
    const ParticleTable t = parse_particle_csv(
        "# made by hand\r\n\r\nlayer, r, material, x, y\r\n0, 0.01, sand, 1.5, -2\r\n\n# middle\n3,2e-3,1,0,0\n",
        "p.csv", kMaterials);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t.x, (std::vector<double>{1.5, 0.0}));
    EXPECT_EQ(t.y, (std::vector<double>{-2.0, 0.0}));
    EXPECT_EQ(t.r, (std::vector<double>{0.01, 2e-3}));
    EXPECT_EQ(t.material, (std::vector<int>{0, 1}));  // by name, then by index
    EXPECT_EQ(t.layer, (std::vector<int>{0, 3}));
}

TEST(ParticleFile, DefaultMaterialAndLayer)
{
    const ParticleTable t = parse_particle_csv("x,y,r\n0,0,1\n2,0,1\n", "p.csv", kMaterials, 1);
    EXPECT_EQ(t.material, (std::vector<int>{1, 1}));
    EXPECT_EQ(t.layer, (std::vector<int>{0, 0}));
    const std::string e = error_of([] { parse_particle_csv("x,y,r\n0,0,1\n", "p.csv", kMaterials); });
    EXPECT_NE(e.find("'material'"), std::string::npos) << e;
}

TEST(ParticleFile, ReadsAFile)
{
    const fs::path p = fs::temp_directory_path() / "stratadem_particles_ok.csv";
    std::ofstream(p) << "x,y,r,material\n0,0,0.5,shale\n";
    const ParticleTable t = read_particle_file(p.string(), kMaterials);
    fs::remove(p);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t.material[0], 1);
}

TEST(ParticleFile, MissingOrDirectory)
{
    std::string e = error_of([] { read_particle_file(kBad + "no_such.csv", kMaterials, 0); });
    EXPECT_NE(e.find("no_such.csv"), std::string::npos) << e;
    EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
    e = error_of([] { read_particle_file(kBad, kMaterials, 0); });
    EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
}

TEST(ParticleFile, Unreadable)
{
    const fs::path p = fs::temp_directory_path() / "stratadem_particles_locked.csv";
    std::ofstream(p) << "x,y,r\n0,0,1\n";
    fs::permissions(p, fs::perms::none);
    const bool readable = std::ifstream(p).good();  // root reads anything
    const std::string e = error_of([&] { read_particle_file(p.string(), kMaterials, 0); });
    fs::remove(p);
    if (readable) GTEST_SKIP() << "running with rights that read any file";
    EXPECT_NE(e.find("cannot be read"), std::string::npos) << e;
}

struct BadParticles {
    const char* file;      // under tests/data/bad
    const char* location;  // "file:line" or "file" the message must start with
    const char* column;    // the column it must name ("" for file-level errors)
    const char* value;     // the value it must quote ("" for file-level errors)
};

const BadParticles kBadParticles[] = {
    {"nan_radius.csv", "nan_radius.csv:4", "'r'", "\"nan\""},
    {"inf_coordinate.csv", "inf_coordinate.csv:3", "'x'", "\"inf\""},
    {"negative_radius.csv", "negative_radius.csv:3", "'r'", "\"-0.02\""},
    {"non_numeric.csv", "non_numeric.csv:2", "'y'", "\"abc\""},
    {"unknown_material.csv", "unknown_material.csv:3", "'material'", "\"clay\""},
    {"negative_layer.csv", "negative_layer.csv:3", "'layer'", "\"-1\""},
    {"missing_column.csv", "missing_column.csv:1", "'y'", "\"x,r\""},
    {"unknown_column.csv", "unknown_column.csv:1", "'z'", ""},
    {"wrong_field_count.csv", "wrong_field_count.csv:3", "", "\"0.1,0.0\""},
    {"empty.csv", "empty.csv: empty file", "", ""},
    {"only_comments.csv", "only_comments.csv: empty file", "", ""},
    {"nan_coordinate.csv", "nan_coordinate.csv:3", "'y'", "\"nan\""},
    {"zero_radius.csv", "zero_radius.csv:4", "'r'", "\"0\""},
    {"overflow.csv", "overflow.csv:3", "'x'", "\"1e999\""},
    {"duplicate_column.csv", "duplicate_column.csv:2", "'x' appears twice", ""},
    {"header_only.csv", "header_only.csv: no particle rows", "", ""},
    // both lines named; "column" and "value" hold what the message must say of the pair
    {"coincident_discs.csv", "coincident_discs.csv:3 and line 5", "coincident", "(0, 0) r 1"},
    {"deep_overlap.csv", "deep_overlap.csv:3 and line 4", "more than half their radii", "0.5 m apart"},
};

class ParticleFileBad : public ::testing::TestWithParam<BadParticles> {};

TEST_P(ParticleFileBad, MessageNamesFileLineColumnAndValue)
{
    const BadParticles& c = GetParam();
    const std::string e = error_of([&] { read_particle_file(kBad + c.file, kMaterials, 0); });
    ASSERT_FALSE(e.empty()) << c.file << " was accepted";
    EXPECT_NE(e.find(kBad + c.location), std::string::npos) << e;
    EXPECT_NE(e.find(c.column), std::string::npos) << e;
    EXPECT_NE(e.find(c.value), std::string::npos) << e;
    EXPECT_NE(e.find("expected"), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(ParticleFile, ParticleFileBad, ::testing::ValuesIn(kBadParticles),
                         [](const ::testing::TestParamInfo<BadParticles>& info) {
                             const std::string f = info.param.file;
                             return f.substr(0, f.find('.'));
                         });

TEST(ParticleFile, EveryBadParticleFileHasACase)
{
    for (const auto& e : fs::directory_iterator(kBad)) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".csv") continue;
        EXPECT_TRUE(std::any_of(std::begin(kBadParticles), std::end(kBadParticles),
                                [&](const BadParticles& c) { return name == c.file; }))
            << name << " has no case in kBadParticles";
    }
}
