#pragma once
//! \file stability_cases.hpp  The matrix of `stratadem study stability`: each case is a small scene
//! of experiments/stability/ with overrides, a stated expected outcome, and the check of that outcome
//! against what the run measured.
#include <string>
#include <vector>

namespace stratadem {

//! What a case must end in.
enum class Expect {
    stable,   //!< runs to the end, no guard, energy bounded (plus the case's own checks)
    refused,  //!< refused before the run: ConfigError (exit status 2), no run directory
    guard     //!< stopped by the stability guard (exit status 3) naming the step, particle and cause
};

//! How the case is run.
enum class CaseMode {
    engine,   //!< in process over the Engine, energy sampled (generic scenes)
    command,  //!< through `stratadem run` (run_scene, experiments/scenes/scene_run.hpp): exit status, run directory,
              //!< log
    onset,    //!< scan dt upward for the onset of instability
    margin,   //!< the onset, then runs at factors of the estimate (0.9 long, then above 1) with the guard on
    offset    //!< the scene and its reference (same scene at the origin) compared particle by particle
};

struct StabilityCase {
    std::string name;                    //!< e.g. "stiff_x1000"
    std::string scene;                   //!< file name under experiments/stability/
    std::vector<std::string> overrides;  //!< --set key=value
    std::string setting;                 //!< the setting in words, for the table
    CaseMode mode = CaseMode::engine;
    Expect expect = Expect::stable;
    std::string expected;           //!< the expected outcome in words
    std::string must_mention;       //!< refused / guard: text the message must contain
    double dt_factor = 0;           //!< > 0: after the build dt = factor x estimate (study-only, bypasses the refusal)
    double dt_explicit_factor = 0;  //!< > 0: time.dt set to factor x the estimate of the scene (checked at build)
    int sample_every = 100;         //!< steps between energy samples
    double max_growth = 0.02;       //!< stable: (E_max - E_0) / E_scale at most; < 0: not checked
    double max_drift = -1;          //!< >= 0: |E_end - E_0| / E_scale at most
    double min_broken_fraction = -1;     //!< >= 0: broken bonds / bonds at the end at least
    std::string reference;               //!< offset: the reference scene (at the origin)
    double offset = 0;                   //!< offset: m in x and y between the scene and the reference
    double max_offset_error = 0;         //!< offset: largest |position - offset - reference| allowed, m
    double onset_reference = 0;          //!< onset: expected onset / estimate (1 for a chain, sqrt 2 hex)
    std::string onset_reference_text;    //!< ... in words
    double onset_tolerance = 0.10;       //!< onset: relative
    long onset_steps = 3000;             //!< onset: steps per trial
    std::vector<double> margin_factors;  //!< margin: the first must stay bounded, the others are judged by the onset
    long margin_first_steps = 100000;    //!< margin: steps of the first factor
    long margin_steps = 30000;           //!< margin: steps of the others (the guard stops them when unstable)
    double wall_limit_s = 60;            //!< the child is killed after this (a hang is a failure)
};

//! A run at dt = factor x estimate (margin cases).
struct FactorRun {
    double factor = 0;
    std::string outcome;  //!< "stable", "guard", "unbounded"
    std::string message;  //!< the guard's message
    long steps = 0;       //!< steps run
};

//! What a case measured (written by the child as JSON, judged by the parent).
struct CaseResult {
    std::string name;
    std::string outcome;              //!< "stable", "refused", "guard", "failed", "timeout", "crashed"
    std::string message;              //!< the error or guard message, or a note
    int exit_status = 0;              //!< command mode: the status of `stratadem run` (exit_code of run_scene)
    bool run_directory_left = false;  //!< command mode: the run directory exists afterwards
    long steps = 0;
    double model_time = 0;           //!< s
    double dt = 0, dt_critical = 0;  //!< s
    int particles = 0;
    double e0 = 0, e_end = 0, e_max = 0, e_scale = 0;  //!< J
    bool energy = false;                               //!< energies were measured
    int bonds = 0, broken = 0;
    long first_break_step = -1, all_broken_step = -1;
    double max_speed = 0;                              //!< m/s, largest sampled free speed
    double onset_stable = 0, onset_unstable = 0;       //!< onset: dt / estimate
    double offset_error = -1;                          //!< offset: m
    double dt_local = 0, dt_global = 0, dt_power = 0;  //!< onset, margin: the estimates of the start state, s
    std::vector<FactorRun> margin;                     //!< margin: in the case's order
    double wall_s = 0;
    bool pass = false;
    std::string verdict;  //!< why it passed or failed

    double growth() const { return e_scale > 0 ? (e_max - e0) / e_scale : 0.0; }
    double drift() const { return e_scale > 0 ? (e_end - e0) / e_scale : 0.0; }
};

//! The full matrix, in table order.
std::vector<StabilityCase> stability_cases();

//! Sets r.pass and r.verdict from the case's expectation.
void judge(const StabilityCase& c, CaseResult& r);

}  // namespace stratadem
