// A coarse fault-fold run killed with SIGKILL in the middle of its fault stage and continued with
// `stratadem run --resume` ends bit-identical to the same run left alone: every snapshot and light
// frame, including those after the depositions that follow the checkpoint it resumed from. Every
// snapshot written before the kill is intact, readable and equal to the uninterrupted one.
#include "core/snapshot_io.hpp"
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

}  // namespace
}  // namespace stratadem
