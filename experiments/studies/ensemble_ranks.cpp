//! \file ensemble_ranks.cpp  An ensemble's MPI ranks by environment (see ensemble_ranks.hpp).
#include "experiments/studies/ensemble_ranks.hpp"

#include "core/io/atomic_file.hpp"
#include "core/io/text_file.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/studies/ensemble_runner.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace stratadem {
namespace {

using nlohmann::json;

//! Parses a non-negative integer environment variable; nullopt when unset or malformed.
std::optional<long> env_int(const char* name)
{
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v, &end, 10);
    if (errno || *end || x < 0) return std::nullopt;
    return x;
}

//! Reads rank r's marker: whether it is there and of this job (then its failed members go to `failures`).
bool read_marker(const std::filesystem::path& dir, const EnsembleRank& rank, int r, std::time_t started_unix,
                 EnsembleFailures& failures)
{
    const std::string text = read_text_file(rank_marker(dir, r));
    if (text.empty()) return false;
    json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || m.value("size", 0) != rank.size) return false;
    const bool same_job = rank.token.empty() ? m.value("started_unix", std::int64_t{0}) >= started_unix - 300
                                             : m.value("token", std::string()) == rank.token;
    if (!same_job) return false;
    if (m.contains("failed"))
        for (const auto& f : m["failed"]) {
            EnsembleMember e;
            e.seed = f.value("seed", std::uint64_t{0});
            e.failed_step = f.value("step", std::string("run"));
            e.exit_status = f.value("exit_status", 0);
            e.log = f.value("log", std::string());
            failures[e.seed] = e;
        }
    return true;
}

//! The MPI rank from the launcher's environment (size 1 when there is none).
EnsembleRank detect_mpi_rank()
{
    EnsembleRank r;
    for (const auto& [size_var, rank_var] :
         {std::pair{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"}, std::pair{"PMI_SIZE", "PMI_RANK"}}) {
        const auto s = env_int(size_var), k = env_int(rank_var);
        if (s && k && *s >= 1 && *k < *s) {
            r.size = static_cast<int>(*s);
            r.rank = static_cast<int>(*k);
            r.source = std::string(size_var) + "/" + rank_var;
            break;
        }
    }
    for (const char* name :
         {"PMIX_NAMESPACE", "OMPI_MCA_ess_base_jobid", "OMPI_MCA_orte_ess_jobid", "OMPI_MCA_orte_hnp_uri"}) {
        const char* v = std::getenv(name);
        if (v && *v) {
            r.token = std::string(name) + "=" + v;
            break;
        }
    }
    return r;
}

//! The task of a Slurm job array, if the environment names one.
std::optional<EnsembleRank> slurm_array_task()
{
    const auto id = env_int("SLURM_ARRAY_TASK_ID"), count = env_int("SLURM_ARRAY_TASK_COUNT");
    if (!id || !count) return std::nullopt;
    const long min = env_int("SLURM_ARRAY_TASK_MIN").value_or(0), step = env_int("SLURM_ARRAY_TASK_STEP").value_or(1);
    const long k = step > 0 && *id >= min && (*id - min) % step == 0 ? (*id - min) / step : -1;
    if (*count < 1 || k < 0 || k >= *count)
        throw std::runtime_error("SLURM_ARRAY_TASK_ID=" + std::to_string(*id) + " is not one of the " +
                                 std::to_string(*count) + " tasks of SLURM_ARRAY_TASK_MIN=" + std::to_string(min) +
                                 ", SLURM_ARRAY_TASK_STEP=" + std::to_string(step) +
                                 " (SLURM_ARRAY_TASK_COUNT): an array like --array=0-7 or 1-8:1 is expected");
    EnsembleRank r;
    r.rank = static_cast<int>(k);
    r.size = static_cast<int>(*count);
    r.array = true;
    r.source = "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT";
    const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
    if (job && *job) r.token = std::string("SLURM_ARRAY_JOB_ID=") + job;
    return r;
}

}  // namespace

EnsembleRank detect_rank()
{
    EnsembleRank r = detect_mpi_rank();
    const std::optional<EnsembleRank> task = slurm_array_task();
    if (!task) return r;
    if (r.size > 1)
        throw std::runtime_error("both MPI ranks (" + r.source + ") and a Slurm job array (" + task->source +
                                 ") share the members here: run the array's tasks without mpirun, or mpirun " +
                                 "outside an array");
    return *task;
}

std::string rank_marker(const std::filesystem::path& dir, int rank)
{
    return (dir / "ranks" / ("rank-" + std::to_string(rank) + ".json")).string();
}

void write_rank_marker(const std::filesystem::path& dir, const EnsembleRank& rank, std::time_t started_unix,
                       const EnsembleFailures& failures)
{
    json marker;
    marker["rank"] = rank.rank;
    marker["size"] = rank.size;
    marker["token"] = rank.token;
    marker["started_unix"] = static_cast<std::int64_t>(started_unix);
    json f = json::array();
    for (const auto& [seed, m] : failures)
        f.push_back({{"seed", seed}, {"step", m.failed_step}, {"exit_status", m.exit_status}, {"log", m.log}});
    marker["failed"] = f;
    write_file_atomically(rank_marker(dir, rank.rank), marker.dump(1) + "\n");
}

bool wait_for_ranks(const std::filesystem::path& dir, const EnsembleRank& rank, std::time_t started_unix,
                    double timeout_s, bool quiet, EnsembleFailures& failures)
{
    if (rank.token.empty())
        std::fprintf(stderr, "stratadem ensemble: warning: no job id in the environment (PMIX_NAMESPACE, ...): "
                             "rank markers are matched by start time\n");
    const auto wait_start = std::chrono::steady_clock::now();
    std::vector<bool> seen(static_cast<std::size_t>(rank.size), false);
    seen[0] = true;
    int waiting = rank.size - 1;
    if (!quiet && waiting > 0)
        std::fprintf(stderr, "ensemble: rank 0 waiting for %d other ranks (at most %s)\n", waiting,
                     Progress::clock(timeout_s).c_str());
    while (waiting > 0) {
        for (int r = 1; r < rank.size; ++r) {
            if (seen[static_cast<std::size_t>(r)] || !read_marker(dir, rank, r, started_unix, failures)) continue;
            seen[static_cast<std::size_t>(r)] = true;
            --waiting;
            if (!quiet) std::fprintf(stderr, "ensemble: rank %d finished (%d to wait for)\n", r, waiting);
        }
        if (waiting == 0) break;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_start).count() > timeout_s) {
            std::string missing;
            for (int r = 1; r < rank.size; ++r)
                if (!seen[static_cast<std::size_t>(r)]) missing += " " + std::to_string(r);
            ensemble_error(ExitStatus::failed, "timed out after " + Progress::clock(timeout_s) + " waiting for ranks" +
                                                   missing + " (their markers " + (dir / "ranks").string() +
                                                   "/rank-R.json); the finished " +
                                                   "members are kept: run the ensemble again to aggregate");
            return false;
        }
        std::this_thread::sleep_for(std::chrono::seconds(2));
    }
    return true;
}

bool all_array_tasks_done(const std::filesystem::path& dir, const EnsembleRank& rank, EnsembleFailures& failures)
{
    EnsembleFailures others;
    for (int r = 0; r < rank.size; ++r)
        if (r != rank.rank && !read_marker(dir, rank, r, 0, others)) return false;
    failures.insert(others.begin(), others.end());
    return true;
}

}  // namespace stratadem
