// Every input the fuzzers found (tests/fuzz/regressions/, see docs/robustness.md#fuzzing), read by the
// scene parser and the particle-file reader: each is refused with a ConfigError or read cleanly (and a
// scene read back from its resolved TOML). Under the asan preset UBSan also checks each read.
#include "core/scene/particle_file.hpp"
#include "core/scene/scene_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace stratadem;
namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(STRATADEM_SOURCE_DIR) / "tests" / "fuzz" / "regressions";

std::vector<fs::path> files_in(const fs::path& dir)
{
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::string text_of(const fs::path& p)
{
    std::ostringstream ss;
    ss << std::ifstream(p, std::ios::binary).rdbuf();
    return ss.str();
}

}  // namespace

TEST(FuzzRegressions, SceneInputsAreRefusedOrReadCleanly)
{
    const auto files = files_in(kRegressions / "scene");
    ASSERT_FALSE(files.empty());
    for (const fs::path& p : files) {
        SCOPED_TRACE(p.filename().string());
        const std::string name = "/nonexistent-stratadem-fuzz/scene.toml";  // as in fuzz_scene_parser
        try {
            const SceneSpec s = parse_scene(text_of(p), name);
            EXPECT_EQ(to_toml(parse_scene(s.resolved_toml, name)), to_toml(s));
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
}

TEST(FuzzRegressions, ParticleInputsAreRefusedOrReadCleanly)
{
    const auto files = files_in(kRegressions / "particle_file");
    ASSERT_FALSE(files.empty());
    for (const fs::path& p : files) {
        SCOPED_TRACE(p.filename().string());
        for (int default_material : {-1, 1}) {
            try {
                const ParticleTable t =
                    parse_particle_csv(text_of(p), "fuzz.csv", {"sand", "shale", "0"}, default_material);
                EXPECT_GT(t.size(), 0u);
                for (std::size_t i = 0; i < t.size(); ++i) EXPECT_GT(t.r[i], 0.0);
            } catch (const ConfigError& e) {
                EXPECT_EQ(std::string(e.what()).rfind("fuzz.csv", 0), 0u) << e.what();
            }
        }
    }
}
