// Test 10: bad scene files, run through the `stratadem` program, each give a clear error naming
// the file, key and value, exit status 2, and leave no run directory behind and an earlier run
// directory byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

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
    void expect_refused(const std::string& scene, const std::string& extra,
                        std::initializer_list<std::string> fragments)
    {
        const fs::path out = dir_ / "run";
        const Outcome o = run_stratadem("run " + scene + " " + extra + " --out " + out.string() + " --quiet", dir_);
        EXPECT_EQ(o.status, 2) << o.output;
        for (const auto& f : fragments)
            EXPECT_NE(o.output.find(f), std::string::npos) << "missing '" << f << "' in: " << o.output;
        EXPECT_FALSE(fs::exists(out)) << "a run directory was left behind for " << scene;
        for (const auto& e : fs::directory_iterator(dir_))
            EXPECT_EQ(e.path().filename().string().find("run.partial"), std::string::npos) << e.path();
    }

    fs::path dir_;
};

const std::string bad = std::string(STRATADEM_SOURCE_DIR) + "/tests/data/bad/";
const std::string verify = std::string(STRATADEM_SOURCE_DIR) + "/experiments/verify/";

//! Every file below `dir` with its bytes (and every folder, as an empty entry).
std::map<std::string, std::string> contents(const fs::path& dir)
{
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        std::stringstream ss;
        if (e.is_regular_file()) ss << std::ifstream(e.path(), std::ios::binary).rdbuf();
        out[fs::relative(e.path(), dir).string()] = ss.str();
    }
    return out;
}

//! A tiny hex-block scene that runs in a few steps and writes two snapshots.
const char* const kTinyScene = R"([scene]
name = "tiny"
gravity = [0.0, 0.0]
[[material]]
name = "rock"
[particles]
source = "hex"
[particles.hex]
rows = 2
cols = 3
radius = 0.01
material = "rock"
[stages]
run_time = 1e-5
)";

//! A scene whose particles come from the CSV file `csv`.
std::string file_scene(const std::string& csv)
{
    return "[scene]\nname = \"csv\"\n[[material]]\nname = \"sand\"\n[particles]\nsource = \"file\"\n"
           "[particles.file]\npath = \"" +
           csv + "\"\nmaterial = \"sand\"\n";
}

//! Files of `kind` (".toml", ".csv") directly in tests/data/bad, sorted.
std::vector<fs::path> bad_files(const std::string& kind)
{
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(bad))
        if (e.path().extension() == kind) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

// Every malformed scene in tests/data/bad, run by the program: exit 2, a message naming the file,
// no run directory, and an earlier run directory (given as --out, and beside the new one) unchanged.
TEST_F(BadInput, EveryBadSceneFileKeepsAnEarlierRun)
{
    const fs::path earlier = dir_ / "earlier";
    std::ofstream(dir_ / "tiny.toml") << kTinyScene;
    ASSERT_EQ(
        run_stratadem("run " + (dir_ / "tiny.toml").string() + " --out " + earlier.string() + " --quiet", dir_).status,
        0);
    const auto before = contents(earlier);
    ASSERT_TRUE(before.count("config.resolved.toml") && before.count("log.txt") &&
                before.count("snapshots/snap_0000.h5"));
    const auto scenes = bad_files(".toml");
    ASSERT_GE(scenes.size(), 35u);
    for (const fs::path& scene : scenes) {
        SCOPED_TRACE(scene.filename().string());
        expect_refused(scene.string(), "", {"stratadem run: error: ", scene.string(), "expected"});
        const Outcome o = run_stratadem("run " + scene.string() + " --out " + earlier.string() + " --quiet", dir_);
        EXPECT_EQ(o.status, 2) << o.output;
        EXPECT_EQ(o.output.find("already exists"), std::string::npos)
            << "the scene must be refused first: " << o.output;
    }
    EXPECT_TRUE(contents(earlier) == before) << "the earlier run directory changed";
}

// Every malformed particle file, through a scene that reads it: exit 2, the CSV named with its line.
TEST_F(BadInput, EveryBadParticleFile)
{
    const auto files = bad_files(".csv");
    ASSERT_GE(files.size(), 16u);
    for (const fs::path& csv : files) {
        SCOPED_TRACE(csv.filename().string());
        const fs::path scene = dir_ / (csv.stem().string() + ".toml");
        std::ofstream(scene) << file_scene(csv.string());
        expect_refused(scene.string(), "", {"stratadem run: error: " + csv.string(), "expected"});
    }
}

// The scene path names a directory, and a scene file that does not exist.
TEST_F(BadInput, SceneIsADirectory)
{
    expect_refused(bad, "", {bad, "is a directory", "expected a scene TOML file"});
}

// --out under a regular file (so its parent cannot be made): refused, the file kept as it was.
TEST_F(BadInput, OutputUnderARegularFile)
{
    const fs::path file = dir_ / "plain.txt";
    std::ofstream(file) << "earlier output\n";
    const Outcome o =
        run_stratadem("run " + verify + "settling_column.toml --out " + (file / "run").string() + " --quiet", dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("cannot create the parent of output directory '" + (file / "run").string() + "'"),
              std::string::npos)
        << o.output;
    EXPECT_EQ(contents(dir_).at("plain.txt"), "earlier output\n");
}

// --out naming an existing regular file: refused, the file kept.
TEST_F(BadInput, OutputIsAnExistingFile)
{
    const fs::path file = dir_ / "plain.txt";
    std::ofstream(file) << "earlier output\n";
    const Outcome o = run_stratadem("run " + verify + "settling_column.toml --out " + file.string() + " --quiet", dir_);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("'" + file.string() + "' already exists"), std::string::npos) << o.output;
    EXPECT_EQ(contents(dir_).at("plain.txt"), "earlier output\n");
}

// --out in a folder without write permission. Root writes anywhere, so there the test is skipped;
// OutputUnderARegularFile covers an unusable parent for root.
TEST_F(BadInput, OutputParentNotWritable)
{
    const fs::path locked = dir_ / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const bool root_like = ::access(locked.c_str(), W_OK) == 0;
    const Outcome o =
        run_stratadem("run " + verify + "settling_column.toml --out " + (locked / "run").string() + " --quiet", dir_);
    fs::permissions(locked, fs::perms::owner_all);
    if (root_like) GTEST_SKIP() << "running with rights that write anywhere (root)";
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("is not writable"), std::string::npos) << o.output;
    EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(BadInput, UnknownKey)
{
    expect_refused(bad + "unknown_key.toml", "", {"unknown_key.toml", "allowed here"});
}
TEST_F(BadInput, WrongType)
{
    expect_refused(bad + "wrong_type.toml", "", {"wrong_type.toml", "key '"});
}
TEST_F(BadInput, NegativeRadius)
{
    expect_refused(bad + "negative_radius.toml", "", {"negative_radius.toml", "radius"});
}
TEST_F(BadInput, ZeroTimeStep)
{
    expect_refused(bad + "dt_zero.toml", "", {"dt_zero.toml", "time.dt", "= 0"});
}
TEST_F(BadInput, NegativeTimeStep)
{
    expect_refused(bad + "dt_negative.toml", "", {"time.dt", "-"});
}
TEST_F(BadInput, MissingParticleFile)
{
    expect_refused(bad + "missing_particle_file.toml", "", {"particles.file.path", "does not exist"});
}
TEST_F(BadInput, MissingSceneFile)
{
    expect_refused(bad + "no_such_scene.toml", "", {"no_such_scene.toml", "does not exist"});
}
TEST_F(BadInput, UnknownOverride)
{
    expect_refused(verify + "settling_column.toml", "--set time.dtt=1", {"time.dtt"});
}
TEST_F(BadInput, BadOverrideValue)
{
    expect_refused(verify + "settling_column.toml", "--set time.safety=2", {"time.safety", "2"});
}

// Radii so small that the disc mass and the critical step underflow to 0: refused when the scene is built.
TEST_F(BadInput, CriticalStepUnderflows)
{
    expect_refused(bad + "tiny_radius.toml", "",
                   {"tiny_radius.toml", "key 'time.dt' = \"auto\"", "is finite and > 0, not 0 s"});
}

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
    EXPECT_EQ(contents(out).at("keep.txt"), "earlier output\n");
}
