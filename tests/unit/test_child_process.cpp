// The one process spawner (experiments/runtime/child_process.hpp): the log (appended or truncated), the
// extra environment, polling, killing, the wall-time limit, errors; a member started with die_with_parent
// is killed with its parent; a child's status against the named exit statuses (exit_status.hpp).
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/exit_status.hpp"
#include "tests/support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace stratadem {
namespace {

using testing::contains;
using testing::TempDir;

std::vector<std::string> sh(const std::string& script)
{
    return {"/bin/sh", "-c", script};
}

TEST(ChildProcess, LogEnvironmentAndStatus)
{
    TempDir tmp("stratadem-child");
    const std::string log = tmp / "log.txt";
    std::ofstream(log) << "before\n";
    const pid_t pid = start_child(sh("echo \"out $MPLBACKEND $EXTRA\"; echo err >&2; read x || echo no-stdin; exit 3"),
                                  {log, true, {"MPLBACKEND=Agg", "EXTRA=1"}});
    EXPECT_EQ(wait_child(pid), 3);
    EXPECT_EQ(read_text_file(log), "before\nout Agg 1\nerr\nno-stdin\n");

    EXPECT_EQ(wait_child(start_child(sh("echo \"[$STRATADEM_PARENT_PID]\""), {log, false})), 0);
    EXPECT_EQ(read_text_file(log), "[]\n") << "truncated, and no parent pid unless asked";
    EXPECT_EQ(wait_child(start_child(sh("echo \"[$STRATADEM_PARENT_PID]\""), {log, false, {}, true})), 0);
    EXPECT_EQ(read_text_file(log), "[" + std::to_string(::getpid()) + "]\n");
}

TEST(ChildProcess, PollKillAndLimit)
{
    TempDir tmp("stratadem-child");
    const pid_t pid = start_child(sh("sleep 30"), {tmp / "log.txt"});
    EXPECT_FALSE(poll_child(pid).has_value());
    EXPECT_EQ(kill_child(pid), -SIGKILL);
    EXPECT_EQ(describe_status(-SIGKILL), "killed by signal 9");
    EXPECT_EQ(describe_status(2), "exit status 2");

    const ChildOutcome hung = run_child(sh("sleep 30"), tmp / "log.txt", 0.2);
    EXPECT_TRUE(hung.timed_out);
    EXPECT_EQ(hung.status, -SIGKILL);
    EXPECT_LT(hung.wall_s, 10);
    const ChildOutcome quick = run_child(sh("exit 4"), tmp / "log.txt", 30);
    EXPECT_FALSE(quick.timed_out);
    EXPECT_EQ(quick.status, 4);
}

TEST(ChildProcess, ErrorsNameWhatFailed)
{
    TempDir tmp("stratadem-child");
    try {
        start_child({tmp / "missing-program"}, {tmp / "log.txt"});
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), "cannot start '" + tmp / "missing-program" + "'")) << e.what();
    }
    try {
        start_child(sh("true"), {tmp / "no-such-folder/log.txt"});
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), "cannot open '" + tmp / "no-such-folder/log.txt" + "'")) << e.what();
    }
    EXPECT_EQ(current_executable().front(), '/');
}

TEST(ExitStatus, NumbersAreTheProcessStatuses)
{
    static_assert(exit_code(ExitStatus::done) == 0 && exit_code(ExitStatus::failed) == 1 &&
                  exit_code(ExitStatus::bad_input) == 2 && exit_code(ExitStatus::guard) == 3 &&
                  exit_code(ExitStatus::not_reached) == 4);
    EXPECT_TRUE(status_is(wait_child(start_child(sh("exit 2"), {"/dev/null"})), ExitStatus::bad_input));
    EXPECT_FALSE(status_is(-SIGKILL, ExitStatus::done));
}

//! Whether the process has ended (gone, or a zombie nobody has reaped yet).
bool ended(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string id, name, state;
    return !(in >> id >> name >> state) || state == "Z";
}

TEST(ChildProcess, AMemberDiesWithItsParent)
{
    // a shell stands in for the ensemble: it starts a long run with STRATADEM_PARENT_PID as die_with_parent
    // sets it, and is killed; the run goes with it
    TempDir tmp("stratadem-child");
    std::string run =
        testing::shell_quote(STRATADEM_BINARY) + " run " +
        testing::shell_quote(testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml"));
    for (const auto& o : testing::small_fault_fold_overrides()) run += " --set " + o;
    run += " --set fault_fold.slip=1000 --out " + testing::shell_quote(tmp / "run") + " --quiet";
    const pid_t parent = start_child(
        sh("STRATADEM_PARENT_PID=$$ " + run + " & echo $! > " + testing::shell_quote(tmp / "pid") + "; wait"),
        {tmp / "log.txt"});
    const auto t0 = std::chrono::steady_clock::now();
    auto waited = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    while (!std::filesystem::exists(tmp / "run/log.txt") && waited() < 120)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const pid_t member = static_cast<pid_t>(std::atol(read_text_file(tmp / "pid").c_str()));
    ASSERT_GT(member, 0) << read_text_file(tmp / "log.txt");
    ASSERT_FALSE(ended(member)) << read_text_file(tmp / "log.txt");
    kill_child(parent);
    while (!ended(member) && waited() < 150) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(ended(member)) << "the member outlived its parent";
    if (!ended(member)) ::kill(member, SIGKILL);
}

}  // namespace
}  // namespace stratadem
