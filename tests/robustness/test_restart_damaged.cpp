// Damaged checkpoints and what `stratadem run --resume` says about run directories it cannot or
// need not continue. A truncated newest checkpoint is refused with a message naming it and the one
// before it is used (the run still ends bit-identical); with both damaged the resume stops with a
// clear error and exit status 2, touching nothing. A flipped byte is caught by the checksum.
#include "core/io/checkpoint_io.hpp"
#include "core/io/provenance.hpp"
#include "../support/restart_helpers.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/file.h>
#include <unistd.h>
#include <vector>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// the restart tests' bonded block: a snapshot every 0.5 s and a checkpoint every 1 s of model time
const std::vector<std::string> kOutput{"--set", "output.snapshot_every=0.5", "--set",
                                       "output.checkpoint_every_time=1.0"};

void truncate_to_half(const std::string& file)
{
    ASSERT_EQ(::truncate(file.c_str(), static_cast<off_t>(fs::file_size(file) / 2)), 0) << file;
}

//! Bytes of every file of a run directory, by relative path (to show that nothing changed).
std::vector<std::pair<std::string, std::string>> contents(const std::string& dir)
{
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file())
            out.emplace_back(fs::relative(e.path(), dir).string(), testing::read_text_file(e.path().string()));
    std::sort(out.begin(), out.end());
    return out;
}

class RestartDamaged : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        tmp_ = new TempDir("stratadem-restart-damaged");
        scene_ = testing::source_path("tests/data/restart_block.toml");
        whole_ = *tmp_ / "whole";
        std::vector<std::string> args{"run", scene_, "--out", whole_, "--quiet"};
        args.insert(args.end(), kOutput.begin(), kOutput.end());
        ASSERT_EQ(testing::run_stratadem(args), 0);
    }
    static void TearDownTestSuite()
    {
        delete tmp_;
        tmp_ = nullptr;
    }

    //! A copy of the finished run that looks unfinished (as if it had failed while writing).
    std::string unfinished_copy(const std::string& name)
    {
        const std::string dir = *tmp_ / name;
        fs::copy(whole_, dir, fs::copy_options::recursive);
        testing::append_line(dir + "/log.txt", "failed: cannot write (simulated)");
        return dir;
    }

    int resume(const std::string& dir, std::string& output)
    {
        // the log lies beside the temporary directory's own entries, never outside it
        const std::string log = *tmp_ / ("resume-" + std::to_string(++resumes_) + ".txt");
        const int status = testing::run_stratadem({"run", "--resume", dir, "--quiet"}, log);
        output = testing::read_text_file(log);
        return status;
    }

    static TempDir* tmp_;
    static std::string scene_, whole_;
    static int resumes_;
};

TempDir* RestartDamaged::tmp_ = nullptr;
std::string RestartDamaged::scene_, RestartDamaged::whole_;
int RestartDamaged::resumes_ = 0;

TEST_F(RestartDamaged, TruncatedNewestIsRefusedAndThePreviousUsed)
{
    const std::string dir = unfinished_copy("truncated");
    const auto ckpts = testing::files_with_suffix(dir + "/checkpoints", ".h5");  // older, newer
    ASSERT_EQ(ckpts.size(), 2u);
    truncate_to_half(ckpts[1]);
    std::string out;
    ASSERT_EQ(resume(dir, out), 0) << out;
    EXPECT_NE(out.find("refused checkpoint '" + ckpts[1] + "'"), std::string::npos) << out;
    EXPECT_NE(out.find("using the one before"), std::string::npos) << out;
    EXPECT_NE(testing::read_text_file(dir + "/log.txt").find("resumed from " + ckpts[0]), std::string::npos);
    EXPECT_EQ(testing::compare_outputs(whole_, dir, "snapshots"), "");
}

TEST_F(RestartDamaged, BothDamagedIsAClearErrorThatTouchesNothing)
{
    const std::string dir = unfinished_copy("both");
    const auto ckpts = testing::files_with_suffix(dir + "/checkpoints", ".h5");  // older, newer
    ASSERT_EQ(ckpts.size(), 2u);
    truncate_to_half(ckpts[0]);
    std::ofstream(ckpts[1], std::ios::trunc) << "";  // empty
    const auto before = contents(dir);
    std::string out;
    EXPECT_EQ(resume(dir, out), 2) << out;
    EXPECT_NE(out.find("no usable checkpoint in '" + dir + "/checkpoints'"), std::string::npos) << out;
    EXPECT_NE(out.find(ckpts[0]), std::string::npos) << out;
    EXPECT_NE(out.find(ckpts[1]), std::string::npos) << out;
    EXPECT_TRUE(contents(dir) == before) << "the run directory changed";
}

TEST_F(RestartDamaged, FinishedRunIsLeftAlone)
{
    const auto before = contents(whole_);
    std::string out;
    EXPECT_EQ(resume(whole_, out), 0) << out;
    EXPECT_TRUE(contents(whole_) == before);
    const std::string copy = *tmp_ / "finished-loud";
    fs::copy(whole_, copy, fs::copy_options::recursive);
    ASSERT_EQ(testing::run_stratadem({"run", "--resume", copy}, copy + ".txt"), 0);
    EXPECT_NE(testing::read_text_file(copy + ".txt").find("is finished"), std::string::npos);
}

TEST_F(RestartDamaged, WhatCannotBeResumedSaysWhy)
{
    std::string out;
    // no checkpoint at all (checkpoints off, failed before the end)
    const std::string none = *tmp_ / "none";
    ASSERT_EQ(testing::run_stratadem({"run", scene_, "--set", "output.checkpoint_every_time=0", "--set",
                                      "output.checkpoint_every_wall=0", "--out", none, "--quiet"}),
              0);
    EXPECT_FALSE(fs::exists(none + "/checkpoints"));
    testing::append_line(none + "/log.txt", "failed: cannot write (simulated)");
    EXPECT_EQ(resume(none, out), 2);
    EXPECT_NE(out.find("no checkpoint in '" + none + "/checkpoints'"), std::string::npos) << out;
    // stopped by the guard: resuming would stop it again
    const std::string guard = unfinished_copy("guard");
    testing::append_line(guard + "/log.txt", "stopped: stability guard at step 7 (t = 0.1 s): runaway");
    EXPECT_EQ(resume(guard, out), 3);
    EXPECT_NE(out.find("stopped by the stability guard"), std::string::npos) << out;
    // not a run directory, or no such directory
    EXPECT_EQ(resume(tmp_->path(), out), 2);
    EXPECT_NE(out.find("not a run directory"), std::string::npos) << out;
    EXPECT_EQ(resume(*tmp_ / "absent", out), 2);
    EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
    // a scene file beside --resume
    EXPECT_EQ(testing::run_stratadem({"run", scene_, "--resume", whole_, "--quiet"}), 2);
    // a run still going (its process holds the lock on log.txt)
    const std::string busy = unfinished_copy("busy");
    const int fd = ::open((busy + "/log.txt").c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX), 0);
    EXPECT_EQ(resume(busy, out), 2);
    EXPECT_NE(out.find("in use by another stratadem process"), std::string::npos) << out;
    ::close(fd);
}

TEST(CheckpointFile, FlippedByteIsCaughtByTheChecksum)
{
    TempDir tmp("stratadem-ckpt-flip");
    const std::string file = tmp / "c.h5";
    Checkpoint c;
    c.f64["data"] = std::vector<double>(500, 1.25);
    c.put("step", std::int64_t{42});
    write_checkpoint(file, c, make_provenance(1, "flip", "", "test"));
    EXPECT_EQ(read_checkpoint(file).int64("step"), 42);
    std::string bytes = testing::read_text_file(file);
    const double v = 1.25;
    const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&v), sizeof v));
    ASSERT_NE(at, std::string::npos);
    bytes[at + 3] ^= 0x10;
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
    try {
        read_checkpoint(file);
        FAIL() << "a damaged checkpoint was accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace stratadem
