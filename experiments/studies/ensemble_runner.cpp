//! \file ensemble_runner.cpp  An ensemble: its folder, its members (what is there, what to run), the run,
//! the MPI ranks' markers, the statistics and their box plots (see ensemble_runner.hpp).
#include "experiments/studies/ensemble_runner.hpp"

#include "core/io/atomic_file.hpp"
#include "core/scene/scene_reader.hpp"
#include "core/io/text_file.hpp"
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/python_script.hpp"
#include "experiments/runtime/run_directory.hpp"
#include "experiments/studies/ensemble_ranks.hpp"
#include "experiments/studies/ensemble_scheduler.hpp"
#include "repro/ensemble.hpp"
#include "repro/cover_faults_run.hpp"
#include "repro/interface_slip_run.hpp"
#include "repro/run_files.hpp"
#include "repro/trishear_fit.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {
namespace {

using Job = EnsembleJob;

//! A resolved configuration as members are compared: without its comment lines, which are provenance (e.g.
//! the absolute path an include was read from, which differs between checkouts), and without the [output]
//! keys of wall-clock cadence (progress_every, checkpoint_every_wall), which cannot change a result (a resumed
//! run gives the same bits as one never stopped); every value is written on its own line.
std::string comparable_configuration(const std::string& toml)
{
    std::istringstream in(toml);
    std::string out, line, table;
    while (std::getline(in, line)) {
        const auto first = line.find_first_not_of(" \t");
        if (first != std::string::npos && line[first] == '#') continue;
        if (first != std::string::npos && line[first] == '[') table = line.substr(first);
        if (table == "[output]" && first != std::string::npos) {
            const std::string key = line.substr(first, line.find_first_of(" =", first) - first);
            if (key == "progress_every" || key == "checkpoint_every_wall") continue;
        }
        out += line;
        out += '\n';
    }
    return out;
}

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

//! What this rank of the ensemble runs in.
struct Ensemble {
    explicit Ensemble(const EnsembleRequest& request) : o(request) {}
    const EnsembleRequest& o;
    std::string scene_name, binary;
    fs::path dir;
    EnsembleRank rank;
    bool mpi = false;
    std::unique_ptr<DirLock> lock;
    std::time_t started_unix = 0;

    std::string member_dir(std::uint64_t seed) const
    {
        return (dir / "members" / ("seed-" + std::to_string(seed))).string();
    }
    std::string member_log(std::uint64_t seed) const
    {
        return (dir / "logs" / ("seed-" + std::to_string(seed) + ".txt")).string();
    }
};

//! The scene and the member binary; a refusal is the exit status to stop with (the error printed).
std::optional<ExitStatus> check_scene_and_binary(Ensemble& e)
{
    const EnsembleRequest& o = e.o;
    std::error_code ec;
    if (o.scene_file.empty() || !fs::is_regular_file(o.scene_file, ec))
        return ensemble_error(ExitStatus::bad_input, "scene file '" + o.scene_file + "' not found");
    try {
        const SceneSpec spec = read_scene(o.scene_file, o.overrides, o.first_seed);
        if (!spec.fault_fold.enabled)
            return ensemble_error(ExitStatus::bad_input, "'" + o.scene_file +
                                                             "' is not a fault-fold scene (no [fault_fold] table): " +
                                                             "ensembles aggregate fault-fold metrics");
        e.scene_name = spec.name;
    } catch (const std::exception& err) {
        return ensemble_error(ExitStatus::bad_input, err.what());
    }
    try {
        e.binary = o.binary.empty() ? current_executable() : o.binary;
    } catch (const std::exception& err) {
        return ensemble_error(ExitStatus::failed, err.what());
    }
    if (::access(e.binary.c_str(), X_OK) != 0)
        return ensemble_error(ExitStatus::bad_input, "cannot execute '" + e.binary + "'");
    return std::nullopt;
}

//! DIR and its subfolders, this rank, and DIR's lock.
std::optional<ExitStatus> open_folder(Ensemble& e)
{
    std::error_code ec;
    e.dir = e.o.out.empty() ? fs::path("runs") / (e.scene_name + "-ensemble") : fs::path(e.o.out);
    const fs::path& dir = e.dir;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        return ensemble_error(ExitStatus::bad_input, "output '" + dir.string() + "' exists and is not a directory");
    for (const char* sub : {"members", "logs"}) {
        fs::create_directories(dir / sub, ec);
        if (ec)
            return ensemble_error(ExitStatus::bad_input,
                                  "cannot create '" + (dir / sub).string() + "': " + ec.message());
    }
    try {
        e.rank = detect_rank();
    } catch (const std::exception& err) {
        return ensemble_error(ExitStatus::bad_input, err.what());
    }
    e.mpi = e.rank.size > 1;
    if (e.mpi) {
        fs::create_directories(dir / "ranks", ec);
        if (ec)
            return ensemble_error(ExitStatus::bad_input,
                                  "cannot create '" + (dir / "ranks").string() + "': " + ec.message());
    }
    try {
        e.lock =
            std::make_unique<DirLock>((dir / (e.mpi ? ".lock-rank-" + std::to_string(e.rank.rank) : ".lock")).string());
    } catch (const std::exception& err) {
        return ensemble_error(ExitStatus::bad_input, err.what());
    }
    if (!e.lock->held())
        return ensemble_error(ExitStatus::bad_input,
                              "another ensemble is running in '" + dir.string() + "' (it holds its lock)");
    e.started_unix = std::time(nullptr);
    if (e.mpi) fs::remove(rank_marker(dir, e.rank.rank), ec);  // a stale marker of an earlier job
    return std::nullopt;
}

//! This rank's members and what each needs, from what is there already; refuses a member directory of
//! another configuration.
std::optional<ExitStatus> plan_members(const Ensemble& e, std::vector<Job>& jobs, int& reused)
{
    const EnsembleRequest& o = e.o;
    std::error_code ec;
    for (int i = 0; i < o.seeds; ++i) {
        if (i % e.rank.size != e.rank.rank) continue;
        Job j;
        j.index = i;
        j.seed = o.first_seed + static_cast<std::uint64_t>(i);
        j.dir = e.member_dir(j.seed);
        j.log = e.member_log(j.seed);
        const MemberState state = member_state(j.dir);
        if (state != MemberState::absent && fs::is_regular_file(fs::path(j.dir) / "config.resolved.toml", ec)) {
            std::string expected;
            try {
                expected = read_scene(o.scene_file, o.overrides, j.seed).resolved_toml;
            } catch (const std::exception& err) {
                return ensemble_error(ExitStatus::bad_input, err.what());
            }
            if (comparable_configuration(read_text_file(fs::path(j.dir) / "config.resolved.toml")) !=
                comparable_configuration(expected))
                return ensemble_error(ExitStatus::bad_input,
                                      "member directory '" + j.dir + "' was run with a different configuration " +
                                          "(config.resolved.toml differs from this scene and --set, comment lines " +
                                          "and wall-clock cadences aside): use another --out");
        }
        j.step = state == MemberState::analysed                                         ? Job::done
                 : state == MemberState::finished                                       ? Job::analyse
                 : state == MemberState::incomplete && !checkpoint_files(j.dir).empty() ? Job::resume
                                                                                        : Job::run;
        reused += j.step == Job::done;
        jobs.push_back(j);
    }
    return std::nullopt;
}

//! Removes half-done member directories (no checkpoint to resume from) and the staging folders of killed runs.
std::optional<ExitStatus> clean_up(const Ensemble& e, const std::vector<Job>& jobs)
{
    std::error_code ec;
    for (const Job& j : jobs) {
        if (j.step == Job::resume && !e.o.quiet)
            std::fprintf(stderr, "ensemble: seed %llu: resuming the unfinished run %s from its newest checkpoint\n",
                         static_cast<unsigned long long>(j.seed), j.dir.c_str());
        if (j.step == Job::run && fs::exists(fs::symlink_status(j.dir, ec))) {
            if (!e.o.quiet)
                std::fprintf(stderr, "ensemble: seed %llu: removing the unfinished run directory %s\n",
                             static_cast<unsigned long long>(j.seed), j.dir.c_str());
            fs::remove_all(j.dir, ec);
            if (ec) return ensemble_error(ExitStatus::failed, "cannot remove '" + j.dir + "': " + ec.message());
        }
        const std::string staging = fs::path(j.dir).filename().string() + ".partial.";
        for (const auto& entry : fs::directory_iterator(e.dir / "members", ec))
            if (entry.path().filename().string().rfind(staging, 0) == 0) fs::remove_all(entry.path(), ec);
    }
    return std::nullopt;
}

void print_plan(const Ensemble& e, const std::vector<Job>& jobs, int reused)
{
    const EnsembleRequest& o = e.o;
    if (o.quiet) return;
    int to_run = 0, to_analyse = 0;
    for (const Job& j : jobs) (j.step == Job::analyse ? to_analyse : to_run) += j.step != Job::done;
    const std::string ranks = e.mpi ? "rank " + std::to_string(e.rank.rank) + " of " + std::to_string(e.rank.size) +
                                          " (" + e.rank.source + "): " + std::to_string(jobs.size()) + " of "
                                    : "";
    std::fprintf(stderr,
                 "ensemble: %s%d members (seeds %llu..%llu) in %s: %d done already, %d to analyse, %d to run, "
                 "%d at a time\n",
                 ranks.c_str(), o.seeds, static_cast<unsigned long long>(o.first_seed),
                 static_cast<unsigned long long>(o.first_seed + static_cast<std::uint64_t>(o.seeds - 1)), e.dir.c_str(),
                 reused, to_analyse, to_run, o.jobs);
    std::fflush(stderr);
}

EnsembleFailures failures_of(const std::vector<Job>& jobs)
{
    EnsembleFailures failures;
    for (const Job& j : jobs)
        if (j.step == Job::failed) {
            EnsembleMember m;
            m.seed = j.seed;
            m.exit_status = j.exit_status;
            m.failed_step = j.failed_step;
            m.log = "logs/seed-" + std::to_string(j.seed) + ".txt";
            failures[j.seed] = m;
        }
    return failures;
}

//! The records of a member's optional file (trishear.json, interface_slip.json) read by `read`; none when the
//! file is absent, or cannot be read (warned about: the member's metrics still count, its rows are missing).
template <class Read> auto read_member_file(std::uint64_t seed, const fs::path& file, Read read) -> decltype(read(""))
{
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return {};
    try {
        return read(file.string());
    } catch (const std::exception& err) {
        std::fprintf(stderr, "stratadem ensemble: warning: seed %llu: cannot read %s: %s\n",
                     static_cast<unsigned long long>(seed), file.c_str(), err.what());
        return {};
    }
}

//! Member `seed` as the statistics see it: its metrics, or why it has none.
EnsembleMember member_of(const Ensemble& e, std::uint64_t seed, const EnsembleFailures& failures)
{
    EnsembleMember m;
    m.seed = seed;
    m.dir = "members/seed-" + std::to_string(seed);
    m.log = "logs/seed-" + std::to_string(seed) + ".txt";
    const std::string run_dir = e.member_dir(seed);
    if (member_state(run_dir) == MemberState::analysed) {
        try {
            m.metrics = read_metrics_file((fs::path(run_dir) / metrics_file_name).string());
            m.ok = true;
        } catch (const std::exception& err) {
            m.failed_step = std::string("read ") + metrics_file_name;
            std::fprintf(stderr, "stratadem ensemble: error: seed %llu: cannot parse %s/%s: %s\n",
                         static_cast<unsigned long long>(seed), run_dir.c_str(), metrics_file_name, err.what());
        }
        if (m.ok) m.trishear = read_member_file(seed, fs::path(run_dir) / trishear_file_name, read_trishear_file);
        if (m.ok)
            m.interface_slip =
                read_member_file(seed, fs::path(run_dir) / interface_slip_file_name, read_interface_slip_file);
        if (m.ok)
            m.cover_faults = read_member_file(seed, fs::path(run_dir) / cover_faults_file_name, read_cover_faults_file);
    } else if (const auto it = failures.find(seed); it != failures.end()) {
        m.failed_step = it->second.failed_step;
        m.exit_status = it->second.exit_status;
        if (!it->second.log.empty()) m.log = it->second.log;
    } else {
        m.failed_step = "unknown (no finished run, no failure reported)";
    }
    return m;
}

//! The trishear fit (fit_run_trishear, as `stratadem trishear` without figures) of each of this rank's
//! analysed members that has no trishear.json yet, one after another. A member that cannot be fitted is
//! noted; a trishear.json that cannot be written is warned about; neither fails the member.
void fit_trishear_members(const Ensemble& e, const std::vector<Job>& jobs)
{
    std::error_code ec;
    for (const Job& j : jobs) {
        if (j.step != Job::done || member_state(j.dir) != MemberState::analysed ||
            fs::exists(fs::path(j.dir) / trishear_file_name, ec))
            continue;
        const auto seed = static_cast<unsigned long long>(j.seed);
        TrishearRunRequest r;
        r.run_dir = j.dir;
        if (!e.o.quiet)
            r.note = [seed](const std::string& line) {
                std::fprintf(stderr, "ensemble: seed %llu: trishear: note: %s\n", seed, line.c_str());
            };
        if (!e.o.quiet) {  // a fit takes seconds (coarse) to minutes (paper resolution)
            std::fprintf(stderr, "ensemble: seed %llu: trishear fit of its pregrowth horizons ...\n", seed);
            std::fflush(stderr);
        }
        const auto t0 = std::chrono::steady_clock::now();
        try {
            const TrishearRunResult fit = fit_run_trishear(r);
            if (!e.o.quiet) {
                std::string slips;
                for (const TrishearFit& f : fit.fits) {
                    char b[96];
                    std::snprintf(b, sizeof b, "%s%.0f m (P/S %.2f, apical %.1f deg)", slips.empty() ? "" : ", ",
                                  f.slip_m, f.result.best.ps, f.result.best.apical_deg);
                    slips += b;
                }
                std::fprintf(stderr, "ensemble: seed %llu: trishear fit at %s in %.0f s\n", seed, slips.c_str(),
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
        } catch (const TrishearInputError& err) {
            if (!e.o.quiet) std::fprintf(stderr, "ensemble: seed %llu: no trishear fit: %s\n", seed, err.what());
        } catch (const std::exception& err) {
            std::fprintf(stderr, "stratadem ensemble: warning: seed %llu: trishear fit not written: %s\n", seed,
                         err.what());
        }
        std::fflush(stderr);
    }
}

//! `measure` (returning its progress note) run on each of this rank's analysed members that has no `file`
//! yet: the interface slip and the cover faults, as their commands measure them without a figure. A member
//! that cannot be measured (AnalysisInputError) is noted as "no WHAT"; a file that cannot be written is
//! warned about; neither fails the member.
template <class Measure>
void measure_members(const Ensemble& e, const std::vector<Job>& jobs, const char* file, const char* what,
                     Measure measure)
{
    std::error_code ec;
    for (const Job& j : jobs) {
        if (j.step != Job::done || member_state(j.dir) != MemberState::analysed ||
            fs::exists(fs::path(j.dir) / file, ec))
            continue;
        const auto seed = static_cast<unsigned long long>(j.seed);
        try {
            const std::string note = measure(j.dir);
            if (!e.o.quiet) std::fprintf(stderr, "ensemble: seed %llu: %s\n", seed, note.c_str());
        } catch (const AnalysisInputError& err) {
            if (!e.o.quiet) std::fprintf(stderr, "ensemble: seed %llu: no %s: %s\n", seed, what, err.what());
        } catch (const std::exception& err) {
            std::fprintf(stderr, "stratadem ensemble: warning: seed %llu: %s not written: %s\n", seed, what,
                         err.what());
        }
        std::fflush(stderr);
    }
}

void measure_interface_slip_members(const Ensemble& e, const std::vector<Job>& jobs)
{
    measure_members(e, jobs, interface_slip_file_name, "interface slip", [](const std::string& dir) {
        InterfaceSlipRunRequest r;
        r.run_dir = dir;
        const InterfaceSlipRunResult m = interface_slip_run(r);
        return "interface slip of " + std::to_string(m.interfaces) + " interfaces over " + std::to_string(m.entries) +
               " entries";
    });
}

void measure_cover_fault_members(const Ensemble& e, const std::vector<Job>& jobs)
{
    measure_members(e, jobs, cover_faults_file_name, "cover faults", [](const std::string& dir) {
        CoverFaultsRunRequest r;
        r.run_dir = dir;
        return "cover faults at " + std::to_string(cover_faults_run(r).measured) + " snapshots";
    });
}

void run_plot(const Ensemble& e)
{
    const EnsembleRequest& o = e.o;
    std::error_code ec;
    if (::access(o.python.c_str(), X_OK) != 0) {
        std::fprintf(stderr,
                     "stratadem ensemble: note: %s not found: no box plots (scripts/plot_ensemble.py draws them)\n",
                     o.python.c_str());
        return;
    }
    const std::string script = find_script(e.binary, "plot_ensemble.py");
    if (script.empty()) {
        std::fprintf(stderr, "stratadem ensemble: note: scripts/plot_ensemble.py not found: no box plots\n");
        return;
    }
    fs::create_directories(e.dir / "figures", ec);
    const std::string png = (e.dir / "figures" / "ensemble_boxplots.png").string();
    const std::string log = (e.dir / "logs" / "plot_ensemble.txt").string();
    try {
        const int status = wait_child(
            start_child({o.python, script, (e.dir / "ensemble.json").string(), png}, {log, false, {"MPLBACKEND=Agg"}}));
        if (!status_is(status, ExitStatus::done) || !fs::is_regular_file(png, ec))
            std::fprintf(stderr, "stratadem ensemble: warning: %s failed (%s): no box plots; see %s\n", script.c_str(),
                         describe_status(status).c_str(), log.c_str());
        else
            std::printf("%s\n", png.c_str());
    } catch (const std::exception& err) {
        std::fprintf(stderr, "stratadem ensemble: warning: cannot run %s: %s\n", script.c_str(), err.what());
    }
}

//! The statistics of every member (ensemble.json, ensemble.md, box plots).
ExitStatus aggregate(const Ensemble& e, const EnsembleFailures& failures)
{
    const EnsembleRequest& o = e.o;
    EnsembleDescription d;
    d.scene = o.scene_file;
    d.scene_name = e.scene_name;
    d.overrides = o.overrides;
    d.first_seed = o.first_seed;
    d.seeds = o.seeds;
    std::vector<EnsembleMember> members;
    int failed = 0;
    for (int i = 0; i < o.seeds; ++i) {
        members.push_back(member_of(e, o.first_seed + static_cast<std::uint64_t>(i), failures));
        failed += !members.back().ok;
    }
    const json ens = aggregate_ensemble(d, members);
    try {
        write_file_atomically((e.dir / "ensemble.json").string(), ens.dump(1) + "\n");
        std::printf("%s\n", (e.dir / "ensemble.json").c_str());
        write_file_atomically((e.dir / "ensemble.md").string(), ensemble_markdown(ens));
        std::printf("%s\n", (e.dir / "ensemble.md").c_str());
    } catch (const std::exception& err) {
        return ensemble_error(ExitStatus::failed, err.what());
    }
    run_plot(e);
    if (failed) {
        std::fprintf(stderr,
                     "stratadem ensemble: %d of %d members failed (see above and %s); statistics of the %d "
                     "finished members written; run the command again to retry the failed ones\n",
                     failed, o.seeds, (e.dir / "ensemble.md").c_str(), o.seeds - failed);
        return ExitStatus::failed;
    }
    return ExitStatus::done;
}

}  // namespace

ExitStatus ensemble_error(ExitStatus status, const std::string& message)
{
    std::fprintf(stderr, "stratadem ensemble: error: %s\n", message.c_str());
    return status;
}

ExitStatus run_ensemble(const EnsembleRequest& o)
{
    Ensemble e(o);
    if (const auto refused = check_scene_and_binary(e)) return *refused;
    if (const auto refused = open_folder(e)) return *refused;
    std::vector<Job> jobs;
    int reused = 0;
    if (const auto refused = plan_members(e, jobs, reused)) return *refused;
    if (const auto refused = clean_up(e, jobs)) return *refused;
    print_plan(e, jobs, reused);

    EnsembleScheduler sched(o, e.binary, static_cast<int>(jobs.size()), reused);
    sched.run(jobs);
    if (o.trishear) fit_trishear_members(e, jobs);
    if (o.interface_slip) measure_interface_slip_members(e, jobs);
    if (o.cover_faults) measure_cover_fault_members(e, jobs);
    EnsembleFailures failures = failures_of(jobs);  // own, then (rank 0) the other ranks'
    std::printf("ensemble: ran %d, analysed %d, reused %d of %zu members%s\n", sched.ran(), sched.analysed(), reused,
                jobs.size(), e.mpi ? (" (rank " + std::to_string(e.rank.rank) + ")").c_str() : "");
    std::fflush(stdout);

    if (e.mpi) {
        try {
            write_rank_marker(e.dir, e.rank, e.started_unix, failures);
        } catch (const std::exception& err) {
            return ensemble_error(ExitStatus::failed, err.what());
        }
        if (e.rank.array) {  // a Slurm array's tasks need not run at once: the one that ends last aggregates
            if (!all_array_tasks_done(e.dir, e.rank, failures)) {
                if (!o.quiet)
                    std::fprintf(stderr, "ensemble: array task %d of %d finished; the last task to finish aggregates\n",
                                 e.rank.rank, e.rank.size);
                return failures.empty() ? ExitStatus::done : ExitStatus::failed;
            }
            if (!o.quiet)
                std::fprintf(stderr, "ensemble: array task %d finished last of %d: aggregating\n", e.rank.rank,
                             e.rank.size);
        } else if (e.rank.rank != 0) {
            if (!o.quiet) std::fprintf(stderr, "ensemble: rank %d finished; rank 0 aggregates\n", e.rank.rank);
            return failures.empty() ? ExitStatus::done : ExitStatus::failed;
        } else if (!wait_for_ranks(e.dir, e.rank, e.started_unix, o.wait_timeout_s, o.quiet, failures)) {
            return ExitStatus::failed;
        }
    }
    return aggregate(e, failures);
}

}  // namespace stratadem
