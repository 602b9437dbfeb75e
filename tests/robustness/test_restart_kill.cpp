// A coarse fault-fold run killed with SIGKILL in the middle of its fault stage and continued with
// `stratadem run --resume` ends bit-identical to the same run left alone: every snapshot and light
// frame, including those after the depositions that follow the checkpoint it resumed from. Every
// snapshot written before the kill is intact, readable and equal to the uninterrupted one. The same
// for a run stopped by SIGINT or SIGTERM, which writes its own checkpoint first.
#include "core/io/snapshot_io.hpp"
#include "../support/restart_helpers.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <csignal>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <vector>

extern char** environ;

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// 1500 x 800 m, coarse, 60 m of slip (a second or two of wall time): a checkpoint every 5 m, a
// snapshot every 10 m, a frame every 4 m, and a growth layer every 20 m up to a sea level 60 m above
// the cover, so that the first one (dozens of discs of random radii) falls after the kill
const std::vector<std::string> kOverrides{"fault_fold.resolution=coarse",
                                          "fault_fold.width=1500",
                                          "fault_fold.height=800",
                                          "fault_fold.settle_time=10",
                                          "fault_fold.slip=60",
                                          "fault_fold.tip_x=750",
                                          "fault_fold.frame_every=4",
                                          "fault_fold.snapshot_every=10",
                                          "fault_fold.growth_interval=5",
                                          "fault_fold.sea_level_offset=60",
                                          "output.checkpoint_every_slip=5",
                                          "output.checkpoint_every_wall=0"};

std::vector<std::string> run_args(const std::string& out)
{
    std::vector<std::string> args{"run", testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml")};
    for (const auto& o : kOverrides) {
        args.push_back("--set");
        args.push_back(o);
    }
    args.insert(args.end(), {"--out", out, "--quiet"});
    return args;
}

//! Starts the stratadem binary (output to `log`) and returns its pid.
pid_t spawn_stratadem(const std::vector<std::string>& args, const std::string& log)
{
    std::vector<std::string> all{STRATADEM_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0 ? pid : -1;
}

TEST(RestartKill, KilledFaultFoldRunResumesBitIdentical)
{
    TempDir tmp("stratadem-restart-kill");
    const std::string whole = tmp / "whole", killed = tmp / "killed", log = tmp / "log.txt";
    ASSERT_EQ(testing::run_stratadem(run_args(whole), log), 0) << testing::read_text_file(log);

    // the same run, killed as soon as its third checkpoint (15 m of slip) is there
    const pid_t pid = spawn_stratadem(run_args(killed), log);
    ASSERT_GT(pid, 0);
    const std::string third = killed + "/checkpoints/ckpt_000002.h5";
    int status = 0;
    bool exited = false;
    while (!fs::exists(third) && !exited) {
        const timespec pause{0, 2000000};  // 2 ms
        nanosleep(&pause, nullptr);
        exited = waitpid(pid, &status, WNOHANG) == pid;
    }
    ASSERT_FALSE(exited) << "the run ended before its third checkpoint: " << testing::read_text_file(log);
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the run finished before it could be killed (status " << status << ")";

    // what the kill left: complete snapshots only, each equal to the uninterrupted run's
    const std::string log_after_kill = testing::read_text_file(killed + "/log.txt");
    ASSERT_EQ(log_after_kill.find("\ndone:"), std::string::npos);
    const std::vector<std::string> before = testing::h5_names(killed, "snapshots");
    ASSERT_GE(before.size(), 2u);  // the pregrowth and the one at 10 m of slip
    EXPECT_EQ(testing::compare_outputs(whole, killed, "snapshots", before), "");
    // two, or three when the kill fell between writing the newest and removing the oldest
    EXPECT_LE(testing::h5_names(killed, "checkpoints").size(), 3u);

    ASSERT_EQ(testing::run_stratadem({"run", "--resume", killed, "--quiet"}, log), 0) << testing::read_text_file(log);
    const std::string resumed_log = testing::read_text_file(killed + "/log.txt");
    EXPECT_NE(resumed_log.find("resumed from " + killed + "/checkpoints/ckpt_00000"), std::string::npos);
    // the depositions after the checkpoint were made again, from the saved random state
    EXPECT_GE(resumed_log.rfind("deposited "), resumed_log.find("resumed from "));
    EXPECT_EQ(testing::compare_outputs(whole, killed, "snapshots"), "");
    EXPECT_EQ(testing::compare_outputs(whole, killed, "frames"), "");
    EXPECT_EQ(testing::h5_names(killed, "checkpoints").size(), 2u);
    EXPECT_TRUE(testing::read_text_file(whole + "/snapshots.xdmf") ==
                testing::read_text_file(killed + "/snapshots.xdmf"))
        << "snapshots.xdmf differs";
    // the time series too: the rows after the checkpoint were written again, the same, none twice
    const std::string thermo = testing::read_text_file(whole + "/thermo.csv");
    EXPECT_GT(std::count(thermo.begin(), thermo.end(), '\n'), 10) << thermo;
    EXPECT_TRUE(thermo == testing::read_text_file(killed + "/thermo.csv")) << "thermo.csv differs";
}

//! SIGINT (Ctrl-C) and SIGTERM (a batch system's limit): the run writes a checkpoint at its next chunk,
//! logs how to continue, exits 130 or 143, and the resumed run ends bit-identical to the run left alone.
class RestartSignal : public ::testing::TestWithParam<int> {};

TEST_P(RestartSignal, InterruptedRunCheckpointsSaysHowToContinueAndResumesBitIdentical)
{
    const int sig = GetParam();
    TempDir tmp("stratadem-restart-signal");
    const std::string whole = tmp / "whole", stopped = tmp / "stopped", log = tmp / "log.txt";
    ASSERT_EQ(testing::run_stratadem(run_args(whole), log), 0) << testing::read_text_file(log);

    const pid_t pid = spawn_stratadem(run_args(stopped), log);
    ASSERT_GT(pid, 0);
    const std::string first = stopped + "/checkpoints/ckpt_000000.h5";  // the fault stage has begun
    int status = 0;
    bool exited = false;
    while (!fs::exists(first) && !exited) {
        const timespec pause{0, 2000000};  // 2 ms
        nanosleep(&pause, nullptr);
        exited = waitpid(pid, &status, WNOHANG) == pid;
    }
    ASSERT_FALSE(exited) << "the run ended before its first checkpoint: " << testing::read_text_file(log);
    ASSERT_EQ(kill(pid, sig), 0);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by the signal itself (status " << status << ")";
    EXPECT_EQ(WEXITSTATUS(status), sig == SIGINT ? 130 : 143);

    const std::string text = testing::read_text_file(stopped + "/log.txt");
    const std::size_t at = text.rfind("\ninterrupted by ");
    ASSERT_NE(at, std::string::npos) << text;
    const std::string line = text.substr(at + 1);
    EXPECT_EQ(line.find('\n'), line.size() - 1) << "the interruption is the log's last line: " << line;
    EXPECT_TRUE(testing::contains(line, sig == SIGINT ? "SIGINT at step " : "SIGTERM at step ")) << line;
    EXPECT_TRUE(testing::contains(line, "continue with: stratadem run --resume " + stopped)) << line;
    EXPECT_TRUE(testing::contains(testing::read_text_file(log), line.substr(0, line.size() - 1)))
        << "and said on the terminal";

    ASSERT_EQ(testing::run_stratadem({"run", "--resume", stopped, "--quiet"}, log), 0) << testing::read_text_file(log);
    EXPECT_EQ(testing::compare_outputs(whole, stopped, "snapshots"), "");
    EXPECT_EQ(testing::compare_outputs(whole, stopped, "frames"), "");
    EXPECT_TRUE(testing::read_text_file(whole + "/thermo.csv") == testing::read_text_file(stopped + "/thermo.csv"))
        << "thermo.csv differs";
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, RestartSignal, ::testing::Values(SIGINT, SIGTERM));

}  // namespace
}  // namespace stratadem
