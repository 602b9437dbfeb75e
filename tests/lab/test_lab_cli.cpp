// `stratadem lab` end to end: a calibrated material, written as a TOML block, included by another
// scene and re-measured reproduces its target; bad requests exit 2 and leave no directory.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace stratadem::testing;
namespace fs = std::filesystem;

namespace {

// hex packing: seed-independent and quick, so that the test is about the calibration loop itself
const char* kLab =
    "[lab]\nmaterial = \"rock\"\npacking = \"hex\"\npreload = 0.0\nmax_strain = 0.003\nstrain_per_step = 2e-7\n";

void write(const std::string& path, const std::string& text)
{
    std::ofstream(path) << text;
}

nlohmann::json read_json(const std::string& path)
{
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

}  // namespace

TEST(LabCli, CalibratedMaterialIncludedAndRemeasuredHitsItsTarget)
{
    TempDir tmp("stratadem-lab");
    write(tmp / "scene.toml", std::string("[scene]\nname = \"cal\"\ngravity = [0.0, 0.0]\n"
                                          "[[material]]\nname = \"rock\"\nkn = 1.0e9\neps_b = 0.02\nbond = \"all\"\n") +
                                  kLab);
    ASSERT_EQ(run_stratadem({"lab", "calibrate", tmp / "scene.toml", "--target", "E=1.5e9", "--seeds", "1",
                             "--tolerance", "0.01", "--out", tmp / "cal", "--quiet"},
                            tmp / "cal.log"),
              0);
    const auto res = read_json(tmp / "cal/results.json");
    EXPECT_TRUE(res["reached"].get<bool>());
    EXPECT_NEAR(res["best"]["achieved"]["E"]["mean"].get<double>(), 1.5e9, 0.01 * 1.5e9);
    ASSERT_TRUE(fs::exists(tmp / "cal/calibrated.toml"));

    // a scene that includes the block (and nothing else for the material) measures the same modulus
    write(tmp / "check.toml",
          "include = [\"cal/calibrated.toml\"]\n[scene]\nname = \"check\"\ngravity = [0.0, 0.0]\n" + std::string(kLab));
    ASSERT_EQ(run_stratadem({"lab", "ucs", tmp / "check.toml", "--out", tmp / "check", "--quiet"}, tmp / "check.log"),
              0);
    const auto ucs = read_json(tmp / "check/results.json");
    EXPECT_NEAR(ucs["young_modulus_Pa"]["mean"].get<double>(), 1.5e9, 0.01 * 1.5e9);
    EXPECT_TRUE(fs::exists(tmp / "check/curves/ucs_seed1.csv"));
}

TEST(LabCli, BadRequestsExitTwoAndLeaveNoDirectory)
{
    TempDir tmp("stratadem-lab");
    write(tmp / "scene.toml",
          std::string("[scene]\nname = \"bad\"\n[[material]]\nname = \"rock\"\nbond = \"all\"\n") + kLab);
    write(tmp / "nolab.toml",
          "[scene]\nname = \"nolab\"\n[[material]]\nname = \"rock\"\n[particles]\nsource = \"hex\"\n"
          "[particles.hex]\nrows = 2\ncols = 2\nradius = 1.0\nmaterial = \"rock\"\n");
    write(tmp / "unbonded.toml", std::string("[scene]\nname = \"u\"\n[[material]]\nname = \"rock\"\n") + kLab);
    const std::vector<std::vector<std::string>> bad{
        {"lab", "calibrate", tmp / "scene.toml", "--target", "E=-1"},
        {"lab", "calibrate", tmp / "scene.toml", "--target", "Young=1e9"},
        {"lab", "calibrate", tmp / "scene.toml", "--target", "E=1e9", "--vary", "density"},
        {"lab", "calibrate", tmp / "unbonded.toml", "--target", "ucs=2e6"},
        {"lab", "ucs", tmp / "nolab.toml"},
        {"lab", "ucs", tmp / "scene.toml", "--set", "lab.width_diameters=5"},
        {"lab", "biaxial", tmp / "scene.toml", "--set", "lab.confining=[-1.0]"},
        {"lab", "ucs", tmp / "missing.toml"}};
    for (auto args : bad) {
        args.push_back("--out");
        args.push_back(tmp / "out");
        std::string line;
        for (const auto& a : args) line += a + " ";
        EXPECT_EQ(run_stratadem(args, tmp / "bad.log"), 2) << line;
        EXPECT_FALSE(fs::exists(tmp / "out")) << line;
    }
    std::ifstream log(tmp / "bad.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("--target"), std::string::npos);
    EXPECT_NE(text.find("lab.width_diameters"), std::string::npos);
    EXPECT_NE(text.find("lab.confining"), std::string::npos);
}
