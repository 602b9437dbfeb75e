// `stratadem ensemble` end to end on a tiny fault-fold section (1500 x 800 m, coarse, 8 m of slip; about a
// second per member): -j 1, -j 2 and two simulated MPI ranks give bit-identical ensemble.json; a rerun
// reruns nothing; deleted, half-done and unanalysed members are redone; a failing member is reported
// with its exit status and log and the others are kept; bad input exits 2.
#include "experiments/commands/ensemble.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

const std::string kScene = "experiments/fault_fold/flexural_slip_weak_growth.toml";
const std::vector<std::string>& kOverrides = testing::small_fault_fold_overrides();

std::vector<std::string> ensemble_args(const std::string& out, const std::vector<std::string>& extra = {})
{
    std::vector<std::string> args{"ensemble", testing::source_path(kScene), "--seeds", "3"};
    for (const auto& o : kOverrides) {
        args.push_back("--set");
        args.push_back(o);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back("--out");
    args.push_back(out);
    return args;
}

//! Runs the binary, returns (status, its stdout + stderr).
std::pair<int, std::string> run(const std::vector<std::string>& args, const TempDir& tmp)
{
    return testing::run_stratadem_capture(args, tmp / "last_output.txt");
}

using testing::contains;

//! Modification times of every member's directory, log.txt and metrics.json.
std::map<std::string, fs::file_time_type> member_times(const std::string& ens)
{
    std::map<std::string, fs::file_time_type> out;
    for (const auto& e : fs::directory_iterator(ens + "/members")) {
        out[e.path().string()] = fs::last_write_time(e.path());
        for (const char* f : {"log.txt", "metrics.json", "snapshots/snap_0002.h5"})
            out[(e.path() / f).string()] = fs::last_write_time(e.path() / f);
    }
    return out;
}

TEST(Ensemble, ParallelAndMpiRanksAreBitIdenticalAndResume)
{
    TempDir tmp("stratadem-ensemble");
    const std::string a = tmp / "a", b = tmp / "b", c = tmp / "c";

    auto [sa, out_a] = run(ensemble_args(a, {"-j", "1"}), tmp);
    ASSERT_EQ(sa, 0) << out_a;
    EXPECT_TRUE(contains(out_a, "ensemble: ran 3, analysed 3, reused 0 of 3 members")) << out_a;
    EXPECT_TRUE(contains(out_a, "3/3 members done")) << out_a;  // progress lines
    auto [sb, out_b] = run(ensemble_args(b, {"-j", "2"}), tmp);
    ASSERT_EQ(sb, 0) << out_b;

    const std::string json_a = read_text_file(a + "/ensemble.json");
    ASSERT_FALSE(json_a.empty());
    EXPECT_EQ(json_a, read_text_file(b + "/ensemble.json")) << "-j 1 and -j 2 differ";
    EXPECT_EQ(read_text_file(a + "/ensemble.md"), read_text_file(b + "/ensemble.md"));
    const auto e = nlohmann::json::parse(json_a);
    EXPECT_EQ(e["format"], "stratadem-ensemble-1");
    EXPECT_TRUE(e["complete"].get<bool>());
    ASSERT_EQ(e["members"].size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(e["members"][i]["seed"], i + 1);
        EXPECT_EQ(e["members"][i]["status"], "done");
        EXPECT_TRUE(fs::is_regular_file(a + "/members/seed-" + std::to_string(i + 1) + "/metrics.json"));
    }
    const auto& slip = e["summary"]["final_slip_m"];
    EXPECT_EQ(slip["n"], 3);
    EXPECT_NEAR(slip["mean"].get<double>(), 8.0, 0.1);
    EXPECT_EQ(e["at_slip"].size(), 6u);  // 250 ... 1500 m: no member gets there
    EXPECT_EQ(e["at_slip"][0]["slip_m"], 250.0);
    EXPECT_EQ(e["at_slip"][0]["metrics"]["tip_height_m"]["n"], 0);
    // seed-dependent values with a spread: the pregrowth thickness of the three packs
    const auto& z = e["final"]["metrics"]["top_pregrowth_z_m"];
    ASSERT_EQ(z["n"], 3);
    EXPECT_GT(z["sd"].get<double>(), 0.0);
    EXPECT_LT(z["ci95"][0].get<double>(), z["mean"].get<double>());
    EXPECT_GT(z["ci95"][1].get<double>(), z["mean"].get<double>());
    if (::access("/usr/bin/python3", X_OK) == 0) {
        EXPECT_TRUE(fs::is_regular_file(a + "/figures/ensemble_boxplots.png"))
            << read_text_file(a + "/logs/plot_ensemble.txt") << out_a;
    }

    // two "MPI ranks" (the launcher's environment variables; rank 0 aggregates) give the same bits
    {
        std::string cmd;
        for (int r = 1; r >= 0; --r) {
            cmd += "env OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=" + std::to_string(r) + " PMIX_NAMESPACE=test-" +
                   std::to_string(::getpid()) + " " + testing::shell_quote(STRATADEM_BINARY);
            for (const auto& arg : ensemble_args(c, {"-j", "1", "--wait-timeout", "120"}))
                cmd += " " + testing::shell_quote(arg);
            cmd += " >" + testing::shell_quote(tmp / ("rank" + std::to_string(r) + ".txt")) + " 2>&1";
            cmd += r == 1 ? " & " : "; s0=$?; wait $!; s1=$?; exit $((s0 * 16 + s1))";
        }
        const int raw = std::system(cmd.c_str());
        ASSERT_TRUE(WIFEXITED(raw));
        EXPECT_EQ(WEXITSTATUS(raw), 0) << read_text_file(tmp / "rank0.txt") << read_text_file(tmp / "rank1.txt");
        EXPECT_TRUE(contains(read_text_file(tmp / "rank1.txt"), "ran 1, analysed 1, reused 0 of 1 members (rank 1)"))
            << read_text_file(tmp / "rank1.txt");
        EXPECT_TRUE(contains(read_text_file(tmp / "rank0.txt"), "ran 2, analysed 2, reused 0 of 2 members (rank 0)"))
            << read_text_file(tmp / "rank0.txt");
        EXPECT_TRUE(fs::is_regular_file(c + "/ranks/rank-1.json"));
        EXPECT_EQ(read_text_file(c + "/ensemble.json"), json_a) << "two MPI ranks differ from -j 1";
    }

    // resume: a rerun reruns nothing and touches no member
    const auto times = member_times(a);
    auto [s2, out2] = run(ensemble_args(a, {"-j", "2"}), tmp);
    ASSERT_EQ(s2, 0) << out2;
    EXPECT_TRUE(contains(out2, "ensemble: ran 0, analysed 0, reused 3 of 3 members")) << out2;
    EXPECT_EQ(member_times(a), times) << "a finished member was rerun";
    EXPECT_EQ(read_text_file(a + "/ensemble.json"), json_a);

    // a deleted member is rerun, the others are not
    fs::remove_all(a + "/members/seed-2");
    auto [s3, out3] = run(ensemble_args(a, {"-j", "2"}), tmp);
    ASSERT_EQ(s3, 0) << out3;
    EXPECT_TRUE(contains(out3, "ensemble: ran 1, analysed 1, reused 2 of 3 members")) << out3;
    for (const char* k : {"/members/seed-1", "/members/seed-3"})
        EXPECT_EQ(fs::last_write_time(a + k + "/log.txt"), times.at(a + k + "/log.txt"));
    EXPECT_EQ(read_text_file(a + "/ensemble.json"), json_a) << "the rerun member gave other bits";

    // a half-done member (killed: no "done:" line) and a leftover staging folder are removed and redone;
    // a finished member without metrics.json is only analysed
    {
        const std::string log = a + "/members/seed-3/log.txt";
        std::string text = read_text_file(log);
        text = text.substr(0, text.rfind("done:"));
        std::ofstream(log, std::ios::trunc) << text;
        fs::create_directories(a + "/members/seed-3.partial.99999/snapshots");
        fs::remove(a + "/members/seed-1/metrics.json");
    }
    auto [s4, out4] = run(ensemble_args(a, {"-j", "1"}), tmp);
    ASSERT_EQ(s4, 0) << out4;
    EXPECT_TRUE(contains(out4, "ensemble: ran 1, analysed 2, reused 1 of 3 members")) << out4;
    EXPECT_TRUE(contains(out4, "removing the unfinished run directory")) << out4;
    EXPECT_FALSE(fs::exists(a + "/members/seed-3.partial.99999"));
    EXPECT_EQ(fs::last_write_time(a + "/members/seed-1/log.txt"), times.at(a + "/members/seed-1/log.txt"));
    EXPECT_EQ(read_text_file(a + "/ensemble.json"), json_a);

    // a checkout elsewhere: the comment lines of a recorded configuration (where an include was read from,
    // an absolute path) do not count, the member is reused
    {
        const std::string cfg = a + "/members/seed-2/config.resolved.toml";
        std::string text = read_text_file(cfg);
        text.insert(text.find('\n') + 1,
                    "# [[material]] and [[pair_rule]] merged from include = [\"/elsewhere/c.toml\"]\n");
        std::ofstream(cfg, std::ios::trunc) << text;
    }
    auto [s4b, out4b] = run(ensemble_args(a, {"-j", "1"}), tmp);
    ASSERT_EQ(s4b, 0) << out4b;
    EXPECT_TRUE(contains(out4b, "ensemble: ran 0, analysed 0, reused 3 of 3 members")) << out4b;
    // nor do the wall-clock cadences of [output] (a member checkpointed more often, its progress lines at
    // another interval): the member is reused; a cadence of model time or slip is configuration
    auto set_line = [&](const std::string& cfg, const std::string& key, const std::string& value) {
        std::string text = read_text_file(cfg);
        const auto at = text.find("\n" + key + " = ");
        ASSERT_NE(at, std::string::npos) << key;
        const auto end = text.find('\n', at + 1);
        text.replace(at + 1, end - at - 1, key + " = " + value);
        std::ofstream(cfg, std::ios::trunc) << text;
    };
    set_line(a + "/members/seed-2/config.resolved.toml", "checkpoint_every_wall", "600.0");
    set_line(a + "/members/seed-3/config.resolved.toml", "progress_every", "1.0");
    auto [s4c, out4c] = run(ensemble_args(a, {"-j", "1"}), tmp);
    ASSERT_EQ(s4c, 0) << out4c;
    EXPECT_TRUE(contains(out4c, "ensemble: ran 0, analysed 0, reused 3 of 3 members")) << out4c;
    const std::string cfg1 = a + "/members/seed-1/config.resolved.toml", saved1 = read_text_file(cfg1);
    set_line(cfg1, "checkpoint_every_slip", "7.0");
    auto [s4d, out4d] = run(ensemble_args(a, {"-j", "1"}), tmp);
    EXPECT_EQ(s4d, 2) << out4d;
    EXPECT_TRUE(contains(out4d, "different configuration")) << out4d;
    std::ofstream(cfg1, std::ios::trunc) << saved1;

    // another configuration in the same folder is refused, and nothing is touched
    const auto times2 = member_times(a);
    auto [s5, out5] = run(ensemble_args(a, {"--set", "fault_fold.slip=6"}), tmp);
    EXPECT_EQ(s5, 2) << out5;
    EXPECT_TRUE(contains(out5, "different configuration")) << out5;
    EXPECT_EQ(member_times(a), times2);

    // a folder whose lock is held (an ensemble running in it) is refused
    {
        const int fd = ::open((a + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
        ASSERT_GE(fd, 0);
        ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
        auto [s6, out6] = run(ensemble_args(a), tmp);
        ::close(fd);
        EXPECT_EQ(s6, 2) << out6;
        EXPECT_TRUE(contains(out6, "another ensemble is running")) << out6;
    }
}

TEST(Ensemble, UnfinishedMemberWithACheckpointIsResumed)
{
    // checkpoints every 2 m of slip: a member killed after one is resumed, not rerun, and gives the same bits
    TempDir tmp("stratadem-ensemble-resume");
    const std::string a = tmp / "a";
    const std::vector<std::string> ckpt{"--set", "output.checkpoint_every_slip=2", "-j", "1"};
    auto [s1, out1] = run(ensemble_args(a, ckpt), tmp);
    ASSERT_EQ(s1, 0) << out1;
    const std::string json_a = read_text_file(a + "/ensemble.json");
    ASSERT_FALSE(fs::is_empty(a + "/members/seed-2/checkpoints"));

    // "killed": seed 2's log loses its done: line and its metrics; seed 3 also loses every checkpoint's bytes
    auto unfinish = [&](const std::string& member) {
        const std::string log = a + "/members/" + member + "/log.txt";
        std::string text = read_text_file(log);
        text = text.substr(0, text.rfind("done:"));
        std::ofstream(log, std::ios::trunc) << text;
        fs::remove(a + "/members/" + member + "/metrics.json");
    };
    unfinish("seed-2");
    unfinish("seed-3");
    for (const auto& e : fs::directory_iterator(a + "/members/seed-3/checkpoints"))
        std::ofstream(e.path(), std::ios::trunc) << "damaged";
    auto [s2, out2] = run(ensemble_args(a, ckpt), tmp);
    ASSERT_EQ(s2, 0) << out2;
    EXPECT_TRUE(contains(out2, "seed 2: resuming the unfinished run")) << out2;
    EXPECT_TRUE(contains(out2, "seed 2: resumed run finished")) << out2;
    EXPECT_TRUE(contains(out2, "seed 3: resume refused (exit 2")) << out2;  // no usable checkpoint
    EXPECT_TRUE(contains(out2, "rerunning from the start")) << out2;
    EXPECT_TRUE(contains(out2, "ensemble: ran 2, analysed 2, reused 1 of 3 members")) << out2;
    EXPECT_TRUE(contains(read_text_file(a + "/members/seed-2/log.txt"), "resumed from")) << "seed 2 was not resumed";
    EXPECT_FALSE(contains(read_text_file(a + "/members/seed-3/log.txt"), "resumed from")) << "seed 3 was not rerun";
    EXPECT_EQ(read_text_file(a + "/ensemble.json"), json_a) << "a resumed or rerun member gave other bits";
}

TEST(Ensemble, FailingMemberIsReportedAndTheOthersKept)
{
    TempDir tmp("stratadem-ensemble");
    // a stand-in for the binary whose run of seed 2 fails with status 3 (the stability guard's status)
    const std::string fake = tmp / "fake-stratadem";
    std::ofstream(fake) << "#!/bin/sh\ncase \" $* \" in *\" --seed 2 \"*) echo 'guard: boom' >&2; exit 3;; esac\nexec "
                        << testing::shell_quote(STRATADEM_BINARY) << " \"$@\"\n";
    fs::permissions(fake, fs::perms::owner_all);

    EnsembleOptions o;
    o.scene_file = testing::source_path(kScene);
    o.seeds = 3;
    o.jobs = 2;
    o.overrides = kOverrides;
    o.out = tmp / "ens";
    o.binary = fake;
    o.python = tmp / "no-python";  // also: a missing python3 is reported, not fatal
    o.quiet = true;
    ::testing::internal::CaptureStderr();
    const ExitStatus status = ensemble_command(o);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(status, ExitStatus::failed) << err;
    EXPECT_TRUE(contains(err, "seed 2: run failed (exit status 3); log " + o.out + "/logs/seed-2.txt")) << err;
    EXPECT_TRUE(contains(err, "1 of 3 members failed")) << err;
    EXPECT_TRUE(contains(err, "no-python not found")) << err;
    EXPECT_TRUE(contains(read_text_file(o.out + "/logs/seed-2.txt"), "guard: boom"));
    EXPECT_TRUE(fs::is_regular_file(o.out + "/members/seed-1/metrics.json"));
    EXPECT_TRUE(fs::is_regular_file(o.out + "/members/seed-3/metrics.json"));
    const auto e = nlohmann::json::parse(read_text_file(o.out + "/ensemble.json"));
    EXPECT_FALSE(e["complete"].get<bool>());
    EXPECT_EQ(e["members_done"], 2);
    EXPECT_EQ(e["members"][1]["status"], "failed");
    EXPECT_EQ(e["members"][1]["exit_status"], 3);
    EXPECT_EQ(e["members"][1]["log"], "logs/seed-2.txt");
    EXPECT_EQ(e["summary"]["final_slip_m"]["n"], 2);
    EXPECT_TRUE(e["summary"]["final_slip_m"]["values"][1].is_null());
    EXPECT_TRUE(contains(read_text_file(o.out + "/ensemble.md"), "seed 2: run exited with status 3"));

    // rerun with the real binary: only the failed member runs, and the ensemble is complete
    const auto t1 = fs::last_write_time(o.out + "/members/seed-1/log.txt");
    o.binary = STRATADEM_BINARY;
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(ensemble_command(o), ExitStatus::done);
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_TRUE(contains(out, "ensemble: ran 1, analysed 1, reused 2 of 3 members")) << out;
    EXPECT_EQ(fs::last_write_time(o.out + "/members/seed-1/log.txt"), t1);
    EXPECT_TRUE(nlohmann::json::parse(read_text_file(o.out + "/ensemble.json"))["complete"].get<bool>());
}

TEST(Ensemble, BadInputExitsTwo)
{
    TempDir tmp("stratadem-ensemble");
    const std::string out = tmp / "ens";
    const std::string scene = testing::source_path(kScene);
    for (const auto& [args, fragment] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"ensemble", scene, "--seeds", "0", "--out", out}, "--seeds must be at least 1"},
             {{"ensemble", scene, "--seeds", "2", "-j", "0", "--out", out}, "-j must be at least 1"},
             {{"ensemble", tmp / "missing.toml", "--seeds", "2", "--out", out}, "not found"},
             {{"ensemble", scene, "--seeds", "2", "--set", "fault_fold.dip=-5", "--out", out}, "fault_fold.dip"},
             {{"ensemble", testing::source_path("tests/data/good_scene.toml"), "--seeds", "2", "--out", out},
              "not a fault-fold scene"},
             {{"ensemble", scene, "--out", out}, "--seeds"},
         }) {
        auto [s, text] = run(args, tmp);
        EXPECT_EQ(s, 2) << text;
        EXPECT_TRUE(contains(text, fragment)) << "missing '" << fragment << "' in: " << text;
        EXPECT_FALSE(fs::exists(out)) << "an ensemble folder was created for bad input: " << text;
    }
    std::ofstream(tmp / "file") << "x";
    auto [s, text] = run({"ensemble", scene, "--seeds", "1", "--out", tmp / "file"}, tmp);
    EXPECT_EQ(s, 2) << text;
    EXPECT_TRUE(contains(text, "not a directory")) << text;
}

}  // namespace
}  // namespace stratadem
