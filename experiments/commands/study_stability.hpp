#pragma once
//! \file study_stability.hpp  `stratadem study stability`: runs the matrix of stiff and extreme cases
//! (experiments/stability/, experiments/studies/stability_cases.cpp), each as a child process with a
//! wall-time limit, checks each against its expected outcome, and writes the table (Markdown, JSON,
//! CSV); optionally splices the table into a Markdown document between marker lines.
#include "experiments/runtime/exit_status.hpp"

#include <string>
#include <vector>

namespace stratadem {

struct StudyStabilityOptions {
    std::string out = "runs/stability-study";  //!< output folder (reused: each case's files are replaced)
    std::string doc;                           //!< "" = none; else the Markdown file that gets the table
    std::string scenes;                        //!< "" = experiments/stability (here, else the source tree)
    std::vector<std::string> only;             //!< case names; empty = all
    bool list = false;                         //!< print the cases and exit
    double time_scale = 1.0;                   //!< multiplies every case's wall-time limit
    // the child side (hidden): run one case in this process and write its result
    std::string run_case;
    std::string case_dir;
};

//! Exit status: done (0) every case passed, failed (1) some failed, bad_input (2) bad options.
ExitStatus study_stability_command(const StudyStabilityOptions& options);

//! Lines between which the table is written in `doc`.
inline const char* const kStabilityTableBegin = "<!-- stability-table:begin (written by stratadem study stability) -->";
inline const char* const kStabilityTableEnd = "<!-- stability-table:end -->";

}  // namespace stratadem
