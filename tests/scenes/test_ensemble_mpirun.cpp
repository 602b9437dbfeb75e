// `mpirun -n 2 stratadem ensemble` for real (OpenMPI's launcher; built only where CMake found mpirun,
// STRATADEM_MPIEXEC): the two ranks share the members (rank r runs index % 2 == r), rank 0 aggregates,
// and ensemble.json is bit-identical to the same ensemble run without MPI. Tiny section of
// test_ensemble.cpp: 3 members, about a second each.
#ifdef STRATADEM_MPIEXEC
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace stratadem {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::vector<std::string> ensemble_args(const std::string& out)
{
    std::vector<std::string> args{"ensemble",
                                  testing::source_path("experiments/fault_fold/flexural_slip_weak_growth.toml"),
                                  "--seeds",
                                  "3",
                                  "-j",
                                  "1",
                                  "--wait-timeout",
                                  "120"};
    for (const auto& o : testing::small_fault_fold_overrides()) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), {"--out", out});
    return args;
}

using testing::contains;
using testing::read_text_file;

TEST(EnsembleMpirun, TwoRanksGiveTheSameBitsAsNoMpi)
{
    TempDir tmp("stratadem-mpirun");
    const std::string plain = tmp / "plain", mpi = tmp / "mpi";
    ASSERT_EQ(testing::run_stratadem(ensemble_args(plain), tmp / "plain.txt"), 0) << read_text_file(tmp / "plain.txt");

    // root needs --allow-run-as-root; two ranks on a machine with fewer free slots need --oversubscribe
    std::string cmd = testing::shell_quote(STRATADEM_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 " +
                      testing::shell_quote(STRATADEM_BINARY);
    for (const auto& a : ensemble_args(mpi)) cmd += " " + testing::shell_quote(a);
    const std::string log = tmp / "mpirun.txt";
    cmd += " >" + testing::shell_quote(log) + " 2>&1";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << read_text_file(log);
    ASSERT_EQ(WEXITSTATUS(raw), 0) << read_text_file(log);
    const std::string out = read_text_file(log);
    // the launcher really made two ranks, and they split the members 2 + 1
    EXPECT_TRUE(contains(out, "rank 0 of 2 (OMPI_COMM_WORLD_SIZE/OMPI_COMM_WORLD_RANK)")) << out;
    EXPECT_TRUE(contains(out, "ran 2, analysed 2, reused 0 of 2 members (rank 0)")) << out;
    EXPECT_TRUE(contains(out, "ran 1, analysed 1, reused 0 of 1 members (rank 1)")) << out;
    EXPECT_FALSE(contains(out, "no job id in the environment")) << out;  // markers matched by mpirun's job id
    const auto marker = nlohmann::json::parse(read_text_file(mpi + "/ranks/rank-1.json"));
    EXPECT_EQ(marker["size"], 2);
    EXPECT_FALSE(marker["token"].get<std::string>().empty());

    const std::string a = read_text_file(plain + "/ensemble.json");
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(read_text_file(mpi + "/ensemble.json"), a) << "mpirun -n 2 differs from the plain ensemble";
    EXPECT_EQ(read_text_file(mpi + "/ensemble.md"), read_text_file(plain + "/ensemble.md"));
    for (int seed = 1; seed <= 3; ++seed) {  // every member's metrics, but for the folder they name
        const std::string m = "/members/seed-" + std::to_string(seed) + "/metrics.json";
        auto x = nlohmann::json::parse(read_text_file(mpi + m)), y = nlohmann::json::parse(read_text_file(plain + m));
        x.erase("run_dir");
        y.erase("run_dir");
        EXPECT_EQ(x.dump(), y.dump()) << "seed " << seed;
    }
}

}  // namespace
}  // namespace stratadem
#endif
