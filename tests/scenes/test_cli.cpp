// The command line itself: --version, --help without Kokkos's options, an unknown subcommand named,
// --set one pair per flag, an empty --out refused, and a bad --seed named as typed.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace stratadem {
namespace {

namespace fs = std::filesystem;

std::string verify_scene(const char* name)
{
    return (fs::path(STRATADEM_SOURCE_DIR) / "experiments/verify" / name).string();
}

TEST(Cli, VersionNamesTheRevisionTheKokkosVersionAndItsBackend)
{
    testing::TempDir tmp("stratadem-version");
    auto [status, text] = testing::run_stratadem_capture({"--version"}, tmp / "out.txt");
    EXPECT_EQ(status, 0) << text;
    EXPECT_EQ(text.rfind("stratadem ", 0), 0u) << text;
    EXPECT_TRUE(testing::contains(text, ", Kokkos ")) << text;
    EXPECT_TRUE(testing::contains(text, "threads: ")) << text;
    const bool backend =
        testing::contains(text, "(Serial,") || testing::contains(text, "(OpenMP,") || testing::contains(text, "(Cuda,");
    EXPECT_TRUE(backend) << text;
}

TEST(Cli, HelpShowsStratademsOptionsAndKokkosHelpShowsKokkoss)
{
    testing::TempDir tmp("stratadem-help");
    auto [status, help] = testing::run_stratadem_capture({"--help"}, tmp / "help.txt");
    EXPECT_EQ(status, 0) << help;
    EXPECT_EQ(help.rfind("stratadem: ", 0), 0u) << "the first line is ours: " << help;
    EXPECT_TRUE(testing::contains(help, "SUBCOMMAND")) << help;
    EXPECT_FALSE(testing::contains(help, "Kokkos command line arguments")) << help;
    auto [run_status, run_help] = testing::run_stratadem_capture({"run", "--help"}, tmp / "run-help.txt");
    EXPECT_EQ(run_status, 0) << run_help;
    EXPECT_FALSE(testing::contains(run_help, "Kokkos command line arguments")) << run_help;
    auto [k_status, kokkos] = testing::run_stratadem_capture({"--kokkos-help"}, tmp / "kokkos.txt");
    EXPECT_EQ(k_status, 0) << kokkos;
    EXPECT_TRUE(testing::contains(kokkos, "Kokkos command line arguments")) << kokkos;
}

TEST(Cli, AnUnknownSubcommandIsNamedWithTheOnesThereAre)
{
    testing::TempDir tmp("stratadem-unknown");
    auto [status, text] = testing::run_stratadem_capture({"rnu", "scene.toml"}, tmp / "out.txt");
    EXPECT_EQ(status, 2) << text;
    EXPECT_TRUE(testing::contains(text, "unknown subcommand 'rnu'")) << text;
    EXPECT_TRUE(
        testing::contains(text, "run, render, analyse, trishear, interface-slip, cover-faults, ensemble, lab, study"))
        << text;
}

TEST(Cli, SetTakesOnePairPerFlagSoTheSceneMayFollowIt)
{
    testing::TempDir tmp("stratadem-set");
    const fs::path out = tmp / "run";
    auto [status, text] =
        testing::run_stratadem_capture({"run", "--set", "stages.run_time=0.01", "--set", "stages.settle_time=0.01",
                                        verify_scene("settling_column.toml"), "--out", out.string(), "--quiet"},
                                       tmp / "out.txt");
    EXPECT_EQ(status, 0) << text;
    const std::string config = testing::read_text_file((out / "config.resolved.toml").string());
    EXPECT_TRUE(testing::contains(config, "run_time = 0.01")) << config;
    EXPECT_TRUE(testing::contains(config, "settle_time = 0.01")) << config;
}

TEST(Cli, AnEmptyOutIsRefusedAndNothingIsWritten)
{
    testing::TempDir tmp("stratadem-empty-out");
    const fs::path cwd = fs::current_path();
    fs::current_path(tmp.path());
    auto [status, text] = testing::run_stratadem_capture(
        {"run", verify_scene("settling_column.toml"), "--out", "", "--quiet"}, tmp / "out.txt");
    fs::current_path(cwd);
    EXPECT_EQ(status, 2) << text;
    EXPECT_TRUE(testing::contains(text, "--out: must not be empty")) << text;
    int entries = 0;
    for (const auto& e : fs::directory_iterator(tmp.path())) entries += e.path().filename() != "out.txt";
    EXPECT_EQ(entries, 0) << "nothing but the captured output in the working folder";
}

TEST(Cli, ASeedIsRefusedAsItWasTyped)
{
    testing::TempDir tmp("stratadem-seed");
    for (const std::string typed : {"-5", "abc", "99999999999999999999"}) {
        auto [status, text] = testing::run_stratadem_capture(
            {"run", verify_scene("settling_column.toml"), "--seed=" + typed, "--out", tmp / "run", "--quiet"},
            tmp / ("out" + std::to_string(typed.size()) + ".txt"));
        EXPECT_EQ(status, 2) << text;
        EXPECT_TRUE(testing::contains(text, "--seed: '" + typed + "' is not an integer from 0 to 9223372036854775807"))
            << text;
        EXPECT_FALSE(fs::exists(tmp / "run"));
    }
}

}  // namespace
}  // namespace stratadem
