//! \file ensemble.cpp  `stratadem ensemble`: members as child processes, resume, MPI ranks by
//! environment, aggregation (see ensemble.hpp).
#include "core/text_file.hpp"
#include "experiments/commands/ensemble.hpp"
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/python_script.hpp"

#include "core/atomic_file.hpp"
#include "core/scene_reader.hpp"
#include "experiments/runtime/progress.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "repro/ensemble.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

using Clock = std::chrono::steady_clock;

int fail(int status, const std::string& message)
{
    std::fprintf(stderr, "stratadem ensemble: error: %s\n", message.c_str());
    return status;
}

//! A resolved configuration without its comment lines: they are provenance (e.g. the absolute path an
//! include was read from, which differs between checkouts), while every value is written on its own line.
std::string without_comment_lines(const std::string& toml)
{
    std::istringstream in(toml);
    std::string out, line;
    while (std::getline(in, line)) {
        const auto first = line.find_first_not_of(" \t");
        if (first != std::string::npos && line[first] == '#') continue;
        out += line;
        out += '\n';
    }
    return out;
}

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

struct Rank {
    int rank = 0, size = 1;
    std::string token;  //!< identifies this mpirun job ("" when unknown)
    std::string source; //!< which variables
};

//! The MPI rank from the launcher's environment (no MPI library).
Rank detect_rank()
{
    Rank r;
    for (const auto& [size_var, rank_var] : {std::pair{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"},
                                             std::pair{"PMI_SIZE", "PMI_RANK"}}) {
        const auto s = env_int(size_var), k = env_int(rank_var);
        if (s && k && *s >= 1 && *k < *s) {
            r.size = static_cast<int>(*s);
            r.rank = static_cast<int>(*k);
            r.source = std::string(size_var) + "/" + rank_var;
            break;
        }
    }
    for (const char* name : {"PMIX_NAMESPACE", "OMPI_MCA_ess_base_jobid", "OMPI_MCA_orte_ess_jobid", "OMPI_MCA_orte_hnp_uri"}) {
        const char* v = std::getenv(name);
        if (v && *v) {
            r.token = std::string(name) + "=" + v;
            break;
        }
    }
    return r;
}

//! scripts/plot_ensemble.py: next to the binary's tree, else the source tree.
std::string find_plot_script(const std::string& binary) { return find_script(binary, "plot_ensemble.py"); }

//! One member of this rank.
struct Job {
    int index = 0;
    std::uint64_t seed = 0;
    std::string dir, log;  //!< paths (under DIR)
    enum Step { run, resume, analyse, done, failed } step = run;  //!< resume: `run --resume` from a checkpoint
    pid_t pid = -1;
    Clock::time_point started;        //!< of the current step
    Clock::time_point first_started;  //!< of the member's first step in this invocation (epoch: not begun)
    bool fresh_run = false;           //!< its first step ran it from the start
    int exit_status = 0;
    std::string failed_step;
};

class Scheduler {
public:
    Scheduler(const EnsembleOptions& o, std::string binary, std::string ens_dir, int own_total, int reused)
        : o_(o), binary_(std::move(binary)), dir_(std::move(ens_dir)), own_total_(own_total), reused_(reused),
          start_(Clock::now()), last_line_(start_)
    {
    }

    //! Runs every job to done or failed.
    void run(std::vector<Job>& jobs)
    {
        queue_.clear();
        running_.clear();
        for (Job& j : jobs)
            if (j.step == Job::run || j.step == Job::resume || j.step == Job::analyse) queue_.push_back(&j);
        to_do_ = static_cast<int>(queue_.size());
        while (!queue_.empty() || !running_.empty()) {
            // analyses first: a finished run is measured before the next run starts
            std::stable_partition(queue_.begin(), queue_.end(), [](const Job* j) { return j->step == Job::analyse; });
            while (static_cast<int>(running_.size()) < o_.jobs && !queue_.empty()) {
                Job* j = queue_.front();
                queue_.pop_front();
                if (start(*j))
                    running_.push_back(j);
                else
                    finished_one(*j);
            }
            bool changed = false;
            for (auto it = running_.begin(); it != running_.end();) {
                const std::optional<int> ended = poll_child((*it)->pid);
                if (!ended) {
                    ++it;
                    continue;
                }
                Job& j = **it;
                it = running_.erase(it);
                changed = true;
                const int status = *ended;
                const double secs = std::chrono::duration<double>(Clock::now() - j.started).count();
                if (j.step == Job::run || j.step == Job::resume) {
                    const bool resumed = j.step == Job::resume;
                    if (status == 0 && member_state(j.dir) != MemberState::incomplete) {
                        ++ran_;
                        note("seed " + std::to_string(j.seed) + (resumed ? ": resumed run finished in " : ": run finished in ") +
                             Progress::clock(secs));
                        j.step = Job::analyse;
                        queue_.push_front(&j);
                    } else if (resumed && status == 2) {
                        // no usable checkpoint (every one refused): start the member again from the beginning
                        note("seed " + std::to_string(j.seed) +
                             ": resume refused (exit 2: no usable checkpoint); rerunning from the start");
                        std::error_code ec;
                        fs::remove_all(j.dir, ec);
                        j.step = Job::run;
                        queue_.push_front(&j);
                    } else {
                        mark_failed(j, "run", status == 0 ? kNoChildStatus : status);
                    }
                } else {
                    if (status == 0 && member_state(j.dir) == MemberState::analysed) {
                        ++analysed_;
                        j.step = Job::done;
                        finished_one(j);
                    } else {
                        mark_failed(j, "analyse", status == 0 ? kNoChildStatus : status);
                    }
                }
            }
            if (!changed) {
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
                if (std::chrono::duration<double>(Clock::now() - last_line_).count() > 300) status_line("");
            }
        }
    }

    int ran() const { return ran_; }
    int analysed() const { return analysed_; }

private:
    bool start(Job& j)
    {
        std::vector<std::string> args{binary_};
        bool append = true;
        if (j.step == Job::resume) {
            args.insert(args.end(), {"run", "--resume", j.dir, "--quiet"});
        } else if (j.step == Job::run) {
            args.push_back("run");
            args.push_back(o_.scene_file);
            for (const auto& s : o_.overrides) {
                args.push_back("--set");
                args.push_back(s);
            }
            args.insert(args.end(), {"--seed", std::to_string(j.seed), "--out", j.dir, "--quiet"});
            append = false;
        } else {
            args.insert(args.end(), {"analyse", j.dir});
        }
        try {
            j.pid = start_child(args, {j.log, append, {}, true});  // a member dies with the ensemble
        } catch (const std::exception& e) {
            std::fprintf(stderr, "stratadem ensemble: error: seed %llu: %s\n", static_cast<unsigned long long>(j.seed),
                         e.what());
            j.failed_step = j.step == Job::analyse ? "analyse" : "run";
            j.step = Job::failed;
            j.exit_status = kNoChildStatus;
            return false;
        }
        j.started = Clock::now();
        if (j.first_started == Clock::time_point{}) {
            j.first_started = j.started;
            j.fresh_run = j.step == Job::run;
        }
        return true;
    }

    void mark_failed(Job& j, const char* step, int status)
    {
        j.step = Job::failed;
        j.failed_step = step;
        j.exit_status = status;
        std::fprintf(stderr, "stratadem ensemble: seed %llu: %s failed (%s); log %s%s\n",
                     static_cast<unsigned long long>(j.seed), step,
                     status == kNoChildStatus ? "no finished output" : describe_status(status).c_str(), j.log.c_str(),
                     std::string(step) == "run" ? (", run log " + j.dir + "/log.txt").c_str() : "");
        finished_one(j);
    }

    void finished_one(Job& j)
    {
        ++finished_;
        if (j.step == Job::done) ++done_now_;
        if (j.step == Job::done && j.first_started != Clock::time_point{}) {
            // members run from the start give the time per member for the ETA; resumed or only analysed
            // ones (shorter) count only until one of those has finished
            const double secs = std::chrono::duration<double>(Clock::now() - j.first_started).count();
            (j.fresh_run ? fresh_ : partial_).add(secs);
        }
        status_line(j.step == Job::done ? "seed " + std::to_string(j.seed) + " done" : "");
    }

    void status_line(const std::string& what)
    {
        last_line_ = Clock::now();
        if (o_.quiet) return;
        const double el = std::chrono::duration<double>(last_line_ - start_).count();
        const int left = to_do_ - finished_;
        std::vector<double> ages;
        for (const Job* r : running_) ages.push_back(std::chrono::duration<double>(last_line_ - r->first_started).count());
        const double mean = fresh_.n > 0 ? fresh_.mean() : partial_.mean();
        // a queued analysis takes seconds: only queued runs count
        const int queued_runs = static_cast<int>(
            std::count_if(queue_.begin(), queue_.end(), [](const Job* q) { return q->step != Job::analyse; }));
        const double eta = eta_of_equal_jobs(mean, ages, queued_runs, o_.jobs);
        std::fprintf(stderr, "ensemble: %s%s%d/%d members done (%d reused), %d to go, elapsed %s, ETA %s\n",
                     what.c_str(), what.empty() ? "" : "; ", reused_ + done_now_, own_total_, reused_, left,
                     Progress::clock(el).c_str(), left == 0 ? "00:00:00" : Progress::clock(eta).c_str());
        std::fflush(stderr);
    }

    void note(const std::string& line)
    {
        if (o_.quiet) return;
        std::fprintf(stderr, "ensemble: %s\n", line.c_str());
        std::fflush(stderr);
    }

    //! Wall times (s) of finished members, from their first step to done.
    struct Durations {
        int n = 0;
        double sum = 0;
        void add(double s) { ++n, sum += s; }
        double mean() const { return n > 0 ? sum / n : NAN; }
    };

    const EnsembleOptions& o_;
    std::string binary_, dir_;
    std::deque<Job*> queue_;     //!< waiting members (a finished run waits here for its analysis)
    std::vector<Job*> running_;  //!< members with a process now
    Durations fresh_, partial_;
    int own_total_, reused_;
    int to_do_ = 0, finished_ = 0, done_now_ = 0, ran_ = 0, analysed_ = 0;
    Clock::time_point start_, last_line_;
};

//! Holds an exclusive flock on `path` for the lifetime of the object.
class DirLock {
public:
    explicit DirLock(const std::string& path)
    {
        fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd_ < 0) throw std::runtime_error("cannot open lock file '" + path + "': " + std::strerror(errno));
        if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            ::close(fd_);
            fd_ = -1;
        }
    }
    ~DirLock()
    {
        if (fd_ >= 0) ::close(fd_);
    }
    DirLock(const DirLock&) = delete;
    DirLock& operator=(const DirLock&) = delete;
    bool held() const { return fd_ >= 0; }

private:
    int fd_ = -1;
};

void run_plot(const EnsembleOptions& o, const std::string& binary, const fs::path& dir)
{
    std::error_code ec;
    if (::access(o.python.c_str(), X_OK) != 0) {
        std::fprintf(stderr, "stratadem ensemble: note: %s not found: no box plots (scripts/plot_ensemble.py draws them)\n",
                     o.python.c_str());
        return;
    }
    const std::string script = find_plot_script(binary);
    if (script.empty()) {
        std::fprintf(stderr, "stratadem ensemble: note: scripts/plot_ensemble.py not found: no box plots\n");
        return;
    }
    fs::create_directories(dir / "figures", ec);
    const std::string png = (dir / "figures" / "ensemble_boxplots.png").string();
    const std::string log = (dir / "logs" / "plot_ensemble.txt").string();
    try {
        const int status =
            wait_child(start_child({o.python, script, (dir / "ensemble.json").string(), png}, {log, false, {"MPLBACKEND=Agg"}}));
        if (status != 0 || !fs::is_regular_file(png, ec))
            std::fprintf(stderr, "stratadem ensemble: warning: %s failed (%s): no box plots; see %s\n", script.c_str(),
                         describe_status(status).c_str(), log.c_str());
        else
            std::printf("%s\n", png.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "stratadem ensemble: warning: cannot run %s: %s\n", script.c_str(), e.what());
    }
}

std::string rank_marker(const fs::path& dir, int rank)
{
    return (dir / "ranks" / ("rank-" + std::to_string(rank) + ".json")).string();
}

} // namespace

int ensemble_command(const EnsembleOptions& o)
{
    // ---- input ------------------------------------------------------------------------------------
    if (o.seeds < 1) return fail(2, "--seeds must be at least 1 (got " + std::to_string(o.seeds) + ")");
    if (o.seeds > 1000000) return fail(2, "--seeds must be at most 1000000 (got " + std::to_string(o.seeds) + ")");
    if (o.jobs < 1) return fail(2, "-j must be at least 1 (got " + std::to_string(o.jobs) + ")");
    if (o.jobs > 4096) return fail(2, "-j must be at most 4096 (got " + std::to_string(o.jobs) + ")");
    if (!(o.wait_timeout_s > 0)) return fail(2, "--wait-timeout must be > 0");
    if (o.first_seed > UINT64_MAX - static_cast<std::uint64_t>(o.seeds - 1))
        return fail(2, "--first-seed + --seeds overflows a 64-bit seed");
    std::error_code ec;
    if (o.scene_file.empty() || !fs::is_regular_file(o.scene_file, ec))
        return fail(2, "scene file '" + o.scene_file + "' not found");
    std::string scene_name;
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.first_seed);
        if (!spec.fault_fold.enabled)
            return fail(2, "'" + o.scene_file + "' is not a fault-fold scene (no [fault_fold] table): ensembles " +
                               "aggregate fault-fold metrics");
        scene_name = spec.name;
    } catch (const std::exception& e) {
        return fail(2, e.what());
    }
    std::string binary;
    try {
        binary = o.binary.empty() ? current_executable() : o.binary;
    } catch (const std::exception& e) {
        return fail(1, e.what());
    }
    if (::access(binary.c_str(), X_OK) != 0) return fail(2, "cannot execute '" + binary + "'");

    const fs::path dir = o.out.empty() ? fs::path("runs") / (scene_name + "-ensemble") : fs::path(o.out);
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        return fail(2, "output '" + dir.string() + "' exists and is not a directory");
    for (const char* sub : {"members", "logs"}) {
        fs::create_directories(dir / sub, ec);
        if (ec) return fail(2, "cannot create '" + (dir / sub).string() + "': " + ec.message());
    }
    const Rank rank = detect_rank();
    const bool mpi = rank.size > 1;
    if (mpi) {
        fs::create_directories(dir / "ranks", ec);
        if (ec) return fail(2, "cannot create '" + (dir / "ranks").string() + "': " + ec.message());
    }
    std::unique_ptr<DirLock> lock;
    try {
        lock = std::make_unique<DirLock>((dir / (mpi ? ".lock-rank-" + std::to_string(rank.rank) : ".lock")).string());
    } catch (const std::exception& e) {
        return fail(2, e.what());
    }
    if (!lock->held()) return fail(2, "another ensemble is running in '" + dir.string() + "' (it holds its lock)");
    const std::time_t started_unix = std::time(nullptr);
    if (mpi) fs::remove(rank_marker(dir, rank.rank), ec);  // a stale marker of an earlier job

    // ---- this rank's members: what is there already -------------------------------------------------
    auto member_dir = [&](std::uint64_t seed) { return (dir / "members" / ("seed-" + std::to_string(seed))).string(); };
    auto member_log = [&](std::uint64_t seed) { return (dir / "logs" / ("seed-" + std::to_string(seed) + ".txt")).string(); };
    std::vector<Job> jobs;
    int reused = 0;
    for (int i = 0; i < o.seeds; ++i) {
        if (i % rank.size != rank.rank) continue;
        Job j;
        j.index = i;
        j.seed = o.first_seed + static_cast<std::uint64_t>(i);
        j.dir = member_dir(j.seed);
        j.log = member_log(j.seed);
        const MemberState state = member_state(j.dir);
        if (state != MemberState::absent && fs::is_regular_file(fs::path(j.dir) / "config.resolved.toml", ec)) {
            std::string expected;
            try {
                expected = read_scene(o.scene_file, o.overrides, j.seed).resolved_toml;
            } catch (const std::exception& e) {
                return fail(2, e.what());
            }
            if (without_comment_lines(read_text_file(fs::path(j.dir) / "config.resolved.toml")) !=
                without_comment_lines(expected))
                return fail(2, "member directory '" + j.dir + "' was run with a different configuration " +
                                   "(config.resolved.toml differs from this scene and --set, comment lines aside): " +
                                   "use another --out");
        }
        j.step = state == MemberState::analysed   ? Job::done
                 : state == MemberState::finished ? Job::analyse
                 : state == MemberState::incomplete && !checkpoint_files(j.dir).empty() ? Job::resume
                                                                              : Job::run;
        reused += j.step == Job::done;
        jobs.push_back(j);
    }
    // clean up: half-done member directories and staging folders left by killed runs
    for (Job& j : jobs) {
        if (j.step == Job::resume && !o.quiet)
            std::fprintf(stderr, "ensemble: seed %llu: resuming the unfinished run %s from its newest checkpoint\n",
                         static_cast<unsigned long long>(j.seed), j.dir.c_str());
        if (j.step == Job::run && fs::exists(fs::symlink_status(j.dir, ec))) {
            if (!o.quiet) std::fprintf(stderr, "ensemble: seed %llu: removing the unfinished run directory %s\n",
                                       static_cast<unsigned long long>(j.seed), j.dir.c_str());
            fs::remove_all(j.dir, ec);
            if (ec) return fail(1, "cannot remove '" + j.dir + "': " + ec.message());
        }
        const std::string staging = fs::path(j.dir).filename().string() + ".partial.";
        for (const auto& e : fs::directory_iterator(dir / "members", ec))
            if (e.path().filename().string().rfind(staging, 0) == 0) fs::remove_all(e.path(), ec);
    }
    const int own_total = static_cast<int>(jobs.size());
    if (!o.quiet) {
        int to_run = 0, to_analyse = 0;
        for (const Job& j : jobs) (j.step == Job::analyse ? to_analyse : to_run) += j.step != Job::done;
        std::fprintf(stderr, "ensemble: %s%d members (seeds %llu..%llu) in %s: %d done already, %d to analyse, %d to run, "
                             "%d at a time\n",
                     mpi ? ("rank " + std::to_string(rank.rank) + " of " + std::to_string(rank.size) + " (" +
                            rank.source + "): " + std::to_string(own_total) + " of ")
                               .c_str()
                         : "",
                     o.seeds, static_cast<unsigned long long>(o.first_seed),
                     static_cast<unsigned long long>(o.first_seed + static_cast<std::uint64_t>(o.seeds - 1)),
                     dir.c_str(), reused, to_analyse, to_run, o.jobs);
        std::fflush(stderr);
    }

    // ---- run ----------------------------------------------------------------------------------------
    Scheduler sched(o, binary, dir.string(), own_total, reused);
    sched.run(jobs);
    std::map<std::uint64_t, EnsembleMember> failures;  // seed -> failure (own and other ranks')
    for (const Job& j : jobs)
        if (j.step == Job::failed) {
            EnsembleMember m;
            m.seed = j.seed;
            m.exit_status = j.exit_status;
            m.failed_step = j.failed_step;
            m.log = "logs/seed-" + std::to_string(j.seed) + ".txt";
            failures[j.seed] = m;
        }
    std::printf("ensemble: ran %d, analysed %d, reused %d of %d members%s\n", sched.ran(), sched.analysed(), reused,
                own_total, mpi ? (" (rank " + std::to_string(rank.rank) + ")").c_str() : "");
    std::fflush(stdout);

    // ---- MPI: markers; rank 0 waits for every rank ---------------------------------------------------
    if (mpi) {
        json marker;
        marker["rank"] = rank.rank;
        marker["size"] = rank.size;
        marker["token"] = rank.token;
        marker["started_unix"] = static_cast<std::int64_t>(started_unix);
        json f = json::array();
        for (const auto& [seed, m] : failures)
            f.push_back({{"seed", seed}, {"step", m.failed_step}, {"exit_status", m.exit_status}, {"log", m.log}});
        marker["failed"] = f;
        try {
            write_file_atomically(rank_marker(dir, rank.rank), marker.dump(1) + "\n");
        } catch (const std::exception& e) {
            return fail(1, e.what());
        }
        if (rank.rank != 0) {
            if (!o.quiet) std::fprintf(stderr, "ensemble: rank %d finished; rank 0 aggregates\n", rank.rank);
            return failures.empty() ? 0 : 1;
        }
        if (rank.token.empty())
            std::fprintf(stderr, "stratadem ensemble: warning: no job id in the environment (PMIX_NAMESPACE, ...): "
                                 "rank markers are matched by start time\n");
        const auto wait_start = Clock::now();
        std::vector<bool> seen(static_cast<std::size_t>(rank.size), false);
        seen[0] = true;
        int waiting = rank.size - 1;
        if (!o.quiet && waiting > 0)
            std::fprintf(stderr, "ensemble: rank 0 waiting for %d other ranks (at most %s)\n", waiting,
                         Progress::clock(o.wait_timeout_s).c_str());
        while (waiting > 0) {
            for (int r = 1; r < rank.size; ++r) {
                if (seen[static_cast<std::size_t>(r)]) continue;
                const std::string text = read_text_file(rank_marker(dir, r));
                if (text.empty()) continue;
                json m = json::parse(text, nullptr, false);
                if (m.is_discarded() || m.value("size", 0) != rank.size) continue;
                const bool same_job = rank.token.empty()
                                          ? m.value("started_unix", std::int64_t{0}) >= started_unix - 300
                                          : m.value("token", std::string()) == rank.token;
                if (!same_job) continue;
                seen[static_cast<std::size_t>(r)] = true;
                --waiting;
                if (m.contains("failed"))
                    for (const auto& f : m["failed"]) {
                        EnsembleMember e;
                        e.seed = f.value("seed", std::uint64_t{0});
                        e.failed_step = f.value("step", std::string("run"));
                        e.exit_status = f.value("exit_status", 0);
                        e.log = f.value("log", std::string());
                        failures[e.seed] = e;
                    }
                if (!o.quiet) std::fprintf(stderr, "ensemble: rank %d finished (%d to wait for)\n", r, waiting);
            }
            if (waiting == 0) break;
            if (std::chrono::duration<double>(Clock::now() - wait_start).count() > o.wait_timeout_s) {
                std::string missing;
                for (int r = 1; r < rank.size; ++r)
                    if (!seen[static_cast<std::size_t>(r)]) missing += " " + std::to_string(r);
                return fail(1, "timed out after " + Progress::clock(o.wait_timeout_s) + " waiting for ranks" + missing +
                                   " (their markers " + (dir / "ranks").string() + "/rank-R.json); the finished " +
                                   "members are kept: run the ensemble again to aggregate");
            }
            std::this_thread::sleep_for(std::chrono::seconds(2));
        }
    }

    // ---- aggregate ------------------------------------------------------------------------------------
    EnsembleDescription d;
    d.scene = o.scene_file;
    d.scene_name = scene_name;
    d.overrides = o.overrides;
    d.first_seed = o.first_seed;
    d.seeds = o.seeds;
    std::vector<EnsembleMember> members;
    int failed = 0;
    for (int i = 0; i < o.seeds; ++i) {
        const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(i);
        EnsembleMember m;
        m.seed = seed;
        m.dir = "members/seed-" + std::to_string(seed);
        m.log = "logs/seed-" + std::to_string(seed) + ".txt";
        const std::string run_dir = member_dir(seed);
        if (member_state(run_dir) == MemberState::analysed) {
            m.metrics = json::parse(read_text_file(fs::path(run_dir) / "metrics.json"), nullptr, false);
            m.ok = m.metrics.is_object() && m.metrics.contains("entries");
            if (!m.ok) {
                m.failed_step = "read metrics.json";
                std::fprintf(stderr, "stratadem ensemble: error: seed %llu: cannot parse %s/metrics.json\n",
                             static_cast<unsigned long long>(seed), run_dir.c_str());
            }
        } else {
            const auto it = failures.find(seed);
            if (it != failures.end()) {
                m.failed_step = it->second.failed_step;
                m.exit_status = it->second.exit_status;
                if (!it->second.log.empty()) m.log = it->second.log;
            } else {
                m.failed_step = "unknown (no finished run, no failure reported)";
            }
        }
        if (!m.ok) {
            m.metrics = json();
            ++failed;
        }
        members.push_back(std::move(m));
    }
    const json ens = aggregate_ensemble(d, members);
    try {
        write_file_atomically((dir / "ensemble.json").string(), ens.dump(1) + "\n");
        std::printf("%s\n", (dir / "ensemble.json").c_str());
        write_file_atomically((dir / "ensemble.md").string(), ensemble_markdown(ens));
        std::printf("%s\n", (dir / "ensemble.md").c_str());
    } catch (const std::exception& e) {
        return fail(1, e.what());
    }
    run_plot(o, binary, dir);
    if (failed) {
        std::fprintf(stderr, "stratadem ensemble: %d of %d members failed (see above and %s); statistics of the %d "
                             "finished members written; run the command again to retry the failed ones\n",
                     failed, o.seeds, (dir / "ensemble.md").c_str(), o.seeds - failed);
        return 1;
    }
    return 0;
}

} // namespace stratadem
