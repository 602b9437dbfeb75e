// The verification scenes of experiments/verify run end to end through the `stratadem` program
// (shortened with --set) and leave a complete run directory.
#include "core/io/snapshot_io.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace {

int run(const std::string& args)
{
    const int raw = std::system((std::string(STRATADEM_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

class VerifyScene : public ::testing::Test {
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/stratadem-verify-XXXXXX";
        dir_ = mkdtemp(tmpl);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

const std::string verify = std::string(STRATADEM_SOURCE_DIR) + "/experiments/verify/";

}  // namespace

TEST_F(VerifyScene, SettlingColumnRunsAndLayersByHeight)
{
    const fs::path out = dir_ / "column";
    ASSERT_EQ(
        run("run " + verify + "settling_column.toml --set stages.settle_time=5 --out " + out.string() + " --quiet"), 0);
    ASSERT_TRUE(fs::exists(out / "config.resolved.toml"));
    ASSERT_TRUE(fs::exists(out / "snapshots.xdmf"));
    const stratadem::Frame last = stratadem::read_snapshot((out / "snapshots" / "snap_0001.h5").string());
    ASSERT_FALSE(last.x.empty());
    int max_layer = 0;
    for (std::size_t i = 0; i < last.x.size(); ++i) {
        EXPECT_EQ(last.layer[i], static_cast<int>(std::max(0.0, last.y[i]) / 55.0)) << "particle " << last.id[i];
        max_layer = std::max(max_layer, last.layer[i]);
    }
    EXPECT_GE(max_layer, 3);  // a 300 m column holds several 55 m layers
}

TEST_F(VerifyScene, BondedHexBlockBreaksInTension)
{
    const fs::path out = dir_ / "hex";
    ASSERT_EQ(run("run " + verify + "bonded_hex_block.toml --out " + out.string() + " --quiet"), 0);
    const stratadem::Frame first = stratadem::read_snapshot((out / "snapshots" / "snap_0000.h5").string());
    fs::path last_file;
    for (const auto& e : fs::directory_iterator(out / "snapshots")) last_file = std::max(last_file, e.path());
    const stratadem::Frame last = stratadem::read_snapshot(last_file.string());
    ASSERT_EQ(first.bond_a.size(), last.bond_a.size());
    EXPECT_GT(first.bond_a.size(), 2u * first.x.size());  // a hex lattice has about 3 bonds per disc
    std::size_t broken0 = 0, broken1 = 0;
    for (auto b : first.bond_broken) broken0 += b;
    for (auto b : last.bond_broken) broken1 += b;
    EXPECT_EQ(broken0, 0u);
    EXPECT_GT(broken1, 0u) << "1.5% extension is past the failure strain of eps_b = 1%";
}
