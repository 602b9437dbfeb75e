#pragma once
//! \file study_error_time.hpp  `stratadem study error-vs-time SCENE.toml --levels
//! RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]]...`: runs a fault-fold scene at every level (resolution x slip rate x
//! time-step safety) as a seeded ensemble (`stratadem ensemble` as a child process: resumable, members already finished
//! are reused), reads each member's wall time, and compares every level's ensemble means against the reference level
//! (repro/error_vs_time.hpp); writes error-vs-time.json / .md and a log-log plot of error against wall
//! time (scripts/plot_error_time.py), and prints the recommended level. docs/error-vs-time.md. The options are an
//! ErrorTimeStudyRequest (experiments/studies/error_time_study.hpp, the study itself and the layout of OUT).
#include "experiments/studies/error_time_study.hpp"

namespace stratadem {

using StudyErrorTimeOptions = ErrorTimeStudyRequest;

//! Refuses (bad_input) --seeds or -j below 1, a --tolerance not a number >= 0, a --noise-factor not a
//! number > 0, a missing scene file, and a --set of a key that each level sets; else runs the study
//! (run_error_time_study). Exit status: done (0) every level complete and the report written; failed (1) a
//! level's ensemble failed or is incomplete (the report of what there is is still written), or an output
//! could not be written; bad_input (2: scene, level, reference, metric, option, or an ensemble refusing its
//! folder).
ExitStatus study_error_time_command(const StudyErrorTimeOptions& options);

}  // namespace stratadem
