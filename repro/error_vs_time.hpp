#pragma once
//! \file error_vs_time.hpp  The comparison behind `stratadem study error-vs-time`: each level (a
//! resolution x slip rate x time-step safety, run as a seeded ensemble) against a reference level (the
//! finest, slowest one): per metric the error of the level's ensemble mean against the reference's, the
//! reference's ensemble sd (the noise floor), and the level's wall time; and the recommendation (the
//! cheapest level whose errors are within the noise floor, or within a stated tolerance).
//! docs/error-vs-time.md defines every number; the study that runs the levels is
//! experiments/studies/error_time_study.*, its command experiments/commands/study_error_time.*.
//!
//! Deterministic: rows in a fixed order (metric list x target slip, then summary metrics), levels in the
//! order given; nothing depends on the machine except the wall times that are passed in.
#include <nlohmann/json.hpp>

#include "core/spec/step_estimate.hpp"

#include <string>
#include <vector>

namespace stratadem {

//! One level of the study and what its ensemble gave.
struct ErrorLevel {
    std::string name;                              //!< "coarse:0.25:0.35"
    std::string resolution;                        //!< coarse | medium | paper
    double slip_rate = 0;                          //!< m/s
    double safety = 0;                             //!< time-step safety factor (dt = safety x critical step)
    StepEstimate estimate = StepEstimate::global;  //!< time.estimate: the critical-step estimate
    double growth_settle_s = 20;                   //!< fault_fold.deposit_settle_time: bound of each growth settle, s
    nlohmann::json ensemble;                       //!< its ensemble.json (repro/ensemble.hpp), null when it has none
    std::vector<double> wall_s;                    //!< wall time of each finished member's run, s (log.txt's done line)
    std::vector<double> element_steps;             //!< elements x steps of each finished member (a machine-free cost)
};

//! A metric of the comparison: an entry metric of ensemble.json at a target slip or at each member's
//! last entry, or a summary metric.
struct ErrorMetric {
    std::string key;     //!< a key of ensemble_entry_metrics() or ensemble_summary_metrics()
    double slip_m = -1;  //!< target slip (an "at_slip" block of ensemble.json); < 0: summary or final
    bool final = false;  //!< the entry metric at each member's last entry ("final" block)
};

struct ErrorStudyCriteria {
    //! Relative tolerance: a metric's allowance is max(noise_factor x sd_ref, tolerance x |mean_ref|).
    double tolerance = 0;
    double noise_factor = 1;  //!< multiplies the reference's sd in the allowance
};

//! The default metrics: the SCIENCE.md §9 quantities (limb dips, monocline widths, fault tip, throw,
//! syncline / anticline widths, growth thickness ratios) at every target slip of `slips`, and the
//! summary metrics (breach slip, P/S, fold widths after breaching).
std::vector<ErrorMetric> default_error_metrics(const std::vector<double>& slips);

//! Parses "KEY" (summary metric), "KEY@SLIP" (entry metric at that target slip, m) or "KEY@final" (entry
//! metric at each member's last entry); throws
//! std::invalid_argument naming the text and the expectation.
ErrorMetric parse_error_metric(const std::string& text);

//! The comparison (format "stratadem-error-vs-time-1"): levels (with mean wall time and cost), rows
//! (metric, slip, unit, reference n / mean / sd, allowance, and per level n, mean, error = mean − mean_ref,
//! |error| / allowance, within), per level the score (the median of |error| / allowance over the scored
//! rows: robust to the rows whose reference sd is small by chance, which with 3 seeds is common) and their
//! RMS, rows within / scored, the verdict (score <= 1), and the recommendation. A row is scored when the
//! reference has n >= 2 and a positive allowance; a scored row where the level has no value counts as
//! an infinite ratio (not within; "missing": true, RMS null).
//! `reference` indexes `levels`.
nlohmann::json compare_error_levels(const std::vector<ErrorLevel>& levels, std::size_t reference,
                                    const std::vector<ErrorMetric>& metrics, const ErrorStudyCriteria& criteria);

//! The reference a study uses when none is named: the finest resolution (paper < medium < coarse), then
//! the slowest slip rate, then the smallest safety factor, then the global estimate (the smaller
//! step), then the longest growth settle; the first of equals.
std::size_t default_reference_level(const std::vector<ErrorLevel>& levels);

//! Markdown: the levels (wall time, cost, score, verdict), the recommendation, and the error table.
std::string error_vs_time_markdown(const nlohmann::json& comparison);

//! Parses the wall time and cost of a finished run from its log.txt's "done:" line ("... N elements,
//! ... M steps, wall time HH:MM:SS"); false when there is no such line.
bool parse_done_line(const std::string& log_file, double& wall_s, double& element_steps);

}  // namespace stratadem
