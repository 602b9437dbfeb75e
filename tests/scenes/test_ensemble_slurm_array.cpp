// An ensemble as the tasks of a Slurm job array (SLURM_ARRAY_TASK_ID among SLURM_ARRAY_TASK_COUNT, faked in
// the environment, run one after the other as a queue may run them): task k runs the members index % 2 == k,
// the task that finds the other's marker when it ends aggregates, and ensemble.json is bit-identical to the
// same ensemble run as one process. Tiny sections as test_ensemble_mpirun.cpp: 3 members, about a second each.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::contains;
using testing::read_text_file;
using testing::TempDir;

std::vector<std::string> ensemble_args(const std::string& out)
{
    std::vector<std::string> args{
        "ensemble", testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml"), "--seeds", "3", "-j",
        "1"};
    for (const auto& o : testing::small_fault_fold_overrides()) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), {"--out", out});
    return args;
}

//! Runs the ensemble with these environment assignments ("NAME=VALUE ..."); returns the exit status.
int run_with_env(const std::string& env, const std::string& out, const std::string& log)
{
    std::string cmd = "env " + env + " " + testing::shell_quote(STRATADEM_BINARY);
    for (const auto& a : ensemble_args(out)) cmd += " " + testing::shell_quote(a);
    cmd += " >>" + testing::shell_quote(log) + " 2>&1";
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(EnsembleSlurmArray, TwoArrayTasksGiveTheSameBitsAsOneProcess)
{
    TempDir tmp("stratadem-slurm-array");
    const std::string plain = tmp / "plain", array = tmp / "array";
    ASSERT_EQ(testing::run_stratadem(ensemble_args(plain), tmp / "plain.txt"), 0) << read_text_file(tmp / "plain.txt");

    // an array --array=1-2 (SLURM_ARRAY_TASK_MIN=1): task id 1 is the first of the two
    const std::string common = "SLURM_ARRAY_JOB_ID=4242 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=1 ";
    const std::string first_log = tmp / "task1.txt", second_log = tmp / "task2.txt";
    ASSERT_EQ(run_with_env(common + "SLURM_ARRAY_TASK_ID=1", array, first_log), 0) << read_text_file(first_log);
    const std::string first = read_text_file(first_log);
    EXPECT_TRUE(contains(first, "rank 0 of 2 (SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT): 2 of 3 members")) << first;
    EXPECT_TRUE(contains(first, "the last task to finish aggregates")) << first;
    EXPECT_FALSE(fs::exists(array + "/ensemble.json")) << "the first task to end does not aggregate";

    ASSERT_EQ(run_with_env(common + "SLURM_ARRAY_TASK_ID=2", array, second_log), 0) << read_text_file(second_log);
    const std::string second = read_text_file(second_log);
    EXPECT_TRUE(contains(second, "rank 1 of 2 (SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT): 1 of 3 members")) << second;
    EXPECT_TRUE(contains(second, "finished last of 2: aggregating")) << second;

    const std::string a = read_text_file(plain + "/ensemble.json");
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(read_text_file(array + "/ensemble.json"), a) << "the array differs from the one-process ensemble";
    EXPECT_EQ(read_text_file(array + "/ensemble.md"), read_text_file(plain + "/ensemble.md"));
}

TEST(EnsembleSlurmArray, ATaskOutsideItsArrayIsRefusedNamingTheVariables)
{
    TempDir tmp("stratadem-slurm-bad");
    const std::string log = tmp / "out.txt";
    EXPECT_EQ(run_with_env("SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_ID=5", tmp / "e", log), 2) << read_text_file(log);
    const std::string out = read_text_file(log);
    EXPECT_TRUE(contains(out, "SLURM_ARRAY_TASK_ID=5 is not one of the 2 tasks")) << out;
    EXPECT_FALSE(fs::exists(tmp / "e/ensemble.json"));
}

}  // namespace
}  // namespace stratadem
