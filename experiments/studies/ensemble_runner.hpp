#pragma once
//! \file ensemble_runner.hpp  An ensemble: N runs of a fault-fold scene that differ only in their seed
//! (S, S+1, ..., S+N-1), their metrics, and the ensemble statistics (`stratadem ensemble`,
//! experiments/commands/ensemble.hpp, is its CLI).
//!
//! Layout of DIR (default runs/<scene name>-ensemble):
//!   members/seed-K/            the run directory of member K (`stratadem run ... --seed K --out ... --quiet`,
//!                              then `stratadem analyse` on it: metrics.json; then, in this process, the
//!                              trishear fit at 250, 500, 750 m of slip where reached: trishear.json; and
//!                              the slip on its layer interfaces: interface_slip.json)
//!   logs/seed-K.txt            stdout and stderr of both processes
//!   ensemble.json, ensemble.md the statistics (repro/ensemble.hpp: aggregate_ensemble, ensemble_markdown)
//!   figures/ensemble_boxplots.png  box plots by scripts/plot_ensemble.py (only if /usr/bin/python3 exists)
//!   ranks/rank-R.json          MPI mode only: rank R's completion marker
//!
//! Each member is a separate process of the same binary (/proc/self/exe), J at a time (posix_spawn and
//! waitpid, experiments/runtime/child_process.hpp; no shell), started in seed order
//! (ensemble_scheduler.hpp); a member killed with the ensemble gets SIGKILL (PR_SET_PDEATHSIG, which the
//! member sets itself: SpawnOptions::die_with_parent). Resuming: a member whose directory holds a finished
//! run (log.txt's last line starts with "done:") is not rerun (only analysed if metrics.json is missing); an
//! unfinished one with a restart checkpoint is continued from it (`run --resume`), and any other member
//! directory (no usable checkpoint; leftover seed-K.partial.* staging folders) is removed and the member
//! rerun. A member directory whose config.resolved.toml differs from what this ensemble would run is never
//! touched: the command refuses (bad_input).
//!
//! Trishear: once this rank's members have run, each analysed member without trishear.json gets the fit of
//! `stratadem trishear` (repro/trishear_fit.hpp: fit_run_trishear; default options, no figures), one member
//! after another in this process; a member it cannot fit (no target slip reached, too few horizons) is noted
//! on stderr and gets no file. The statistics read every member's trishear.json there is (with
//! --no-trishear too, which only skips the fits) into the trishear rows of ensemble.json (repro/ensemble.hpp).
//! Interface slip likewise: each analysed member without interface_slip.json gets `stratadem interface-slip`'s
//! measurement (repro/interface_slip_run.hpp; default options, no figure), and every member's file there is
//! gives the interface-slip rows (--no-interface-slip only skips the measurement). Cover faults likewise
//! (repro/cover_faults_run.hpp, cover_faults.json, the cover-fault rows; --no-cover-faults).
//!
//! MPI (no MPI library; ensemble_ranks.hpp): when OMPI_COMM_WORLD_SIZE / OMPI_COMM_WORLD_RANK (else
//! PMI_SIZE / PMI_RANK) are set, rank r of size s handles the members with index % s == r (index = seed -
//! S), J at a time. Every rank with s > 1 then writes DIR/ranks/rank-r.json (its failed members, the job
//! token, the rank count). Rank 0 alone aggregates, once it has found a marker of the same job for every
//! other rank (polled every 2 s for at most --wait-timeout seconds, default 48 h, counted from when rank 0
//! has finished its own members; on a timeout it exits 1 and a rerun of the whole mpirun resumes). The job
//! token is the first set of PMIX_NAMESPACE, OMPI_MCA_ess_base_jobid, OMPI_MCA_orte_ess_jobid,
//! OMPI_MCA_orte_hnp_uri; without one, a marker counts if its rank started at most 300 s before rank 0.
//! DIR must be on a file system all ranks share. Ranks lock DIR/.lock-rank-R (a plain run: DIR/.lock), so
//! an MPI ensemble and a plain one must not share DIR at once.
//!
//! Exit status: done (0) every member done and the statistics written; failed (1) a member failed (its exit
//! status and log are reported; the finished members are kept and the statistics of those are written, with
//! "complete": false), an output could not be written, or rank 0 timed out waiting; bad_input (2: N < 1,
//! J < 1, a missing or invalid scene, not a fault-fold scene, an unusable DIR, another ensemble holding
//! DIR's lock, a member directory from a different configuration). A missing python3 or a failing plot
//! script is reported on stderr but does not change the status.
#include "experiments/runtime/exit_status.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace stratadem {

struct EnsembleRequest {
    std::string scene_file;
    int seeds = 0;                            //!< N >= 1
    std::uint64_t first_seed = 1;             //!< S
    int jobs = 1;                             //!< J >= 1: members at a time (per rank under MPI)
    std::vector<std::string> overrides;       //!< "key=value", passed to every member's run
    std::string out;                          //!< "" = runs/<scene name>-ensemble
    double wait_timeout_s = 48 * 3600.0;      //!< MPI rank 0: longest wait for the other ranks
    bool quiet = false;                       //!< no progress lines on stderr
    bool trishear = true;                     //!< fit trishear to members without trishear.json (--no-trishear)
    bool interface_slip = true;               //!< measure members without interface_slip.json (--no-interface-slip)
    bool cover_faults = true;                 //!< measure members without cover_faults.json (--no-cover-faults)
    std::string binary;                       //!< the stratadem binary for members ("" = /proc/self/exe)
    std::string python = "/usr/bin/python3";  //!< for scripts/plot_ensemble.py
};

//! Runs (or resumes) the ensemble described above; N, J, the wait timeout and the seed range are
//! checked by the caller (ensemble_command). Progress on stderr ("ensemble: ..." lines with members
//! done / total, at each member's end and every 5 min, with an ETA from the mean wall time of the members
//! finished so far, J at a time: eta_of_equal_jobs in progress.hpp), the files written on stdout, and a
//! last line "ensemble: ran R, analysed A, reused U of N members" (on each rank, for its own members).
ExitStatus run_ensemble(const EnsembleRequest& request);

//! Prints "stratadem ensemble: error: MESSAGE" on stderr; returns `status`.
ExitStatus ensemble_error(ExitStatus status, const std::string& message);

}  // namespace stratadem
