//! \file ensemble_ranks.cpp  An ensemble's MPI ranks by environment (see ensemble_ranks.hpp).
#include "experiments/studies/ensemble_ranks.hpp"

#include "core/atomic_file.hpp"
#include "core/text_file.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/studies/ensemble_runner.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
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

}  // namespace

EnsembleRank detect_rank()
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

}  // namespace stratadem
