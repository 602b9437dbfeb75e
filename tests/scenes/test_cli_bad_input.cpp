// Test 10: bad scene files, run through the `stratadem` program, each give a clear error naming
// the file, key and value, exit status 2, and leave no run directory behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status = -1;
    std::string output;
};

//! Runs `stratadem ARGS` with stdout and stderr captured; returns the exit status and the text.
Outcome run_stratadem(const std::string& args, const fs::path& dir)
{
    const fs::path log = dir / "output.txt";
    const std::string cmd = std::string(STRATADEM_BINARY) + " " + args + " > " + log.string() + " 2>&1";
    const int raw = std::system(cmd.c_str());
    Outcome o;
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    o.output = ss.str();
    return o;
}

class BadInput : public ::testing::Test {
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/stratadem-badinput-XXXXXX";
        dir_ = mkdtemp(tmpl);
    }
    void TearDown() override { fs::remove_all(dir_); }

    //! Expect exit 2, the message to contain every fragment, and no run directory.
    void expect_refused(const std::string& scene, const std::string& extra, std::initializer_list<std::string> fragments)
    {
        const fs::path out = dir_ / "run";
        const Outcome o = run_stratadem("run " + scene + " " + extra + " --out " + out.string() + " --quiet", dir_);
        EXPECT_EQ(o.status, 2) << o.output;
        for (const auto& f : fragments) EXPECT_NE(o.output.find(f), std::string::npos) << "missing '" << f << "' in: " << o.output;
        EXPECT_FALSE(fs::exists(out)) << "a run directory was left behind for " << scene;
        for (const auto& e : fs::directory_iterator(dir_))
            EXPECT_EQ(e.path().filename().string().find("run.partial"), std::string::npos) << e.path();
    }

    fs::path dir_;
};

const std::string bad = std::string(STRATADEM_SOURCE_DIR) + "/tests/data/bad/";
const std::string verify = std::string(STRATADEM_SOURCE_DIR) + "/experiments/verify/";

} // namespace

TEST_F(BadInput, UnknownKey) { expect_refused(bad + "unknown_key.toml", "", {"unknown_key.toml", "allowed here"}); }
TEST_F(BadInput, WrongType) { expect_refused(bad + "wrong_type.toml", "", {"wrong_type.toml", "key '"}); }
TEST_F(BadInput, NegativeRadius) { expect_refused(bad + "negative_radius.toml", "", {"negative_radius.toml", "radius"}); }
TEST_F(BadInput, ZeroTimeStep) { expect_refused(bad + "dt_zero.toml", "", {"dt_zero.toml", "time.dt", "= 0"}); }
TEST_F(BadInput, NegativeTimeStep) { expect_refused(bad + "dt_negative.toml", "", {"time.dt", "-"}); }
TEST_F(BadInput, MissingParticleFile) { expect_refused(bad + "missing_particle_file.toml", "", {"particles.file.path", "does not exist"}); }
TEST_F(BadInput, MissingSceneFile) { expect_refused(bad + "no_such_scene.toml", "", {"no_such_scene.toml", "does not exist"}); }
TEST_F(BadInput, UnknownOverride) { expect_refused(verify + "settling_column.toml", "--set time.dtt=1", {"time.dtt"}); }
TEST_F(BadInput, BadOverrideValue) { expect_refused(verify + "settling_column.toml", "--set time.safety=2", {"time.safety", "2"}); }

// An explicit dt above the critical step is refused before the run.
TEST_F(BadInput, TimeStepAboveCritical)
{
    expect_refused(verify + "settling_column.toml", "--set time.dt=1.0", {"time.dt", "critical time step"});
}

// An existing output directory is refused and left as it was.
TEST_F(BadInput, ExistingOutputDirectoryIsKept)
{
    const fs::path out = dir_ / "existing";
    fs::create_directories(out);
    std::ofstream(out / "keep.txt") << "earlier output\n";
    const Outcome o = run_stratadem("run " + verify + "settling_column.toml --out " + out.string() + " --quiet", dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("already exists"), std::string::npos) << o.output;
    EXPECT_TRUE(fs::exists(out / "keep.txt"));
    EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1);
}
