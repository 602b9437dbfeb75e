#pragma once
//! \file error_time_study.hpp  The error-vs-time study (`stratadem study error-vs-time`,
//! experiments/commands/study_error_time.hpp, is its CLI): its levels (RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]],
//! checked against the scene), each run as a seeded ensemble (`stratadem ensemble` as a child process:
//! resumable, members already finished are reused), each member's wall time read back, every level's ensemble
//! means compared against the reference level's (repro/error_vs_time.hpp), and the report: error-vs-time.json
//! / .md and a log-log plot of error against wall time (scripts/plot_error_time.py). docs/error-vs-time.md.
//!
//! Layout of OUT (default runs/<scene name>-error-vs-time):
//!   levels/RES_RATE_SAFETY/   the level's ensemble folder (members/, ensemble.json, ...)
//!   logs/RES_RATE_SAFETY.txt  the ensemble's stdout and stderr
//!   error-vs-time.json, error-vs-time.md, figures/error_vs_time.png
#include "experiments/runtime/exit_status.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace stratadem {

struct ErrorTimeStudyRequest {
    std::string scene_file;
    std::vector<std::string> levels;     //!< "RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]]": coarse|medium|paper, m/s, (0, 1],
                                         //!< global|local, s >= 0 (default: the scene's)
    std::string reference;               //!< a level as in `levels`; "" = finest, slowest, smallest safety
    int seeds = 3;                       //!< members per level (seeds S .. S+N-1)
    std::uint64_t first_seed = 1;        //!< S
    int jobs = 1;                        //!< members run at a time (passed to each ensemble as -j)
    std::vector<std::string> overrides;  //!< "key=value" for every member (e.g. fault_fold.slip=500)
    std::vector<std::string> metrics;    //!< "KEY" or "KEY@SLIP"; empty = default_error_metrics
    double tolerance = 0;                //!< relative tolerance (0: the noise floor only)
    double noise_factor = 1;             //!< multiplies the reference's sd in the allowance
    std::string out;                     //!< "" = runs/<scene name>-error-vs-time
    std::string doc;                     //!< "" = none; else the Markdown file whose marked block gets the table
    bool report_only = false;            //!< run nothing: compare the ensembles already in OUT
    //! "LEVEL=DIR" (with report_only): LEVEL's ensemble is read from DIR, an ensemble folder or one kept in
    //! docs/ensembles/data (its members' logs in seed-K/), instead of OUT/levels/SLUG
    std::vector<std::string> ensembles;
    bool quiet = false;
    std::string binary;  //!< the stratadem binary for the ensembles ("" = /proc/self/exe)
};

//! Runs (or resumes) the study described above and prints the files written and the recommended level;
//! N, J, the tolerance, the noise factor, the scene file's existence and the --set keys are checked by the
//! caller (study_error_time_command). Exit status: done (0) every level complete and the report written;
//! failed (1) a level's ensemble failed or is incomplete (the report of what there is is still written), or
//! an output could not be written; bad_input (2: scene, level, reference, metric, or an ensemble refusing its
//! folder).
ExitStatus run_error_time_study(const ErrorTimeStudyRequest& request);

//! The key that each level sets (and --set may not) which the --set text `set` ("key=value") gives; nullptr
//! when it gives none of them.
const char* level_key_of(const std::string& set);

//! `v` as printf's %g writes it: the numbers of a level's name, folder and --set, and of the study's messages.
std::string printf_g(double v);

//! Prints "stratadem study error-vs-time: error: MESSAGE" on stderr; returns `status`.
ExitStatus error_time_study_error(ExitStatus status, const std::string& message);

//! The lines of a --doc Markdown file between which the study writes its tables.
inline const char* const kErrorTimeTableBegin =
    "<!-- error-vs-time:begin (written by stratadem study error-vs-time) -->";
inline const char* const kErrorTimeTableEnd = "<!-- error-vs-time:end -->";

}  // namespace stratadem
