//! \file cli.cpp  The stratadem command line: subcommands, their options, dispatch (see cli.hpp).
#include "experiments/commands/cli.hpp"

#include "experiments/commands/analyse.hpp"
#include "experiments/commands/ensemble.hpp"
#include "experiments/commands/cover_faults.hpp"
#include "experiments/commands/interface_slip.hpp"
#include "experiments/commands/lab.hpp"
#include "experiments/commands/render.hpp"
#include "experiments/commands/run.hpp"
#include "experiments/commands/study_error_time.hpp"
#include "experiments/commands/study_stability.hpp"
#include "experiments/commands/trishear.hpp"
#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/exit_status.hpp"
#include "core/io/provenance.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <Kokkos_Core.hpp>
#include <memory>

namespace stratadem {
namespace {

//! The option takes one value per flag and may be given again: `--set a=1 --set b=2 scene.toml` (a
//! vector option would otherwise swallow the words after it, the scene file included).
template <class T>
CLI::Option* add_repeatable(CLI::App* cmd, const std::string& name, std::vector<T>& values, const std::string& help)
{
    return cmd->add_option(name, values, help)
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

//! A path that must not be the empty string (`--out ""` would write into the current folder).
const CLI::Validator
    kNonEmpty([](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); }, "PATH");

//! A seed as typed: digits only, at most 2^63 - 1 (scene.seed's range), named in the message as typed
//! (a uint64 option would take "-5" as 18446744073709551611).
const CLI::Validator kSeed(
    [](std::string& s) {
        const bool digits = !s.empty() && s.size() <= 19 && s.find_first_not_of("0123456789") == std::string::npos;
        if (digits && std::stoull(s) <= 9223372036854775807ULL) return std::string();
        return "'" + s + "' is not an integer from 0 to 9223372036854775807";
    },
    "SEED");

const char* const kSubcommands[] = {"run",          "render",   "analyse", "trishear", "interface-slip",
                                    "cover-faults", "ensemble", "lab",     "study"};

//! An unknown first word is named, with the subcommands there are (CLI11 would only say that one is required).
bool known_subcommand_or_option(const char* word)
{
    if (word[0] == '-') return true;
    for (const char* s : kSubcommands)
        if (std::string(word) == s) return true;
    return false;
}

//! Kokkos's own options are the --kokkos-* ones (e.g. --kokkos-num-threads=2, --kokkos-help); only they go
//! to Kokkos, so that --help shows stratadem's options alone. Returns the other words, argv[0] first.
std::vector<char*> split_kokkos_options(int argc, char** argv, std::vector<char*>& kokkos_args)
{
    std::vector<char*> rest{argv[0]};
    kokkos_args = {argv[0]};
    for (int i = 1; i < argc; ++i)
        (std::string(argv[i]).rfind("--kokkos-", 0) == 0 ? kokkos_args : rest).push_back(argv[i]);
    return rest;
}

//! A subcommand's CLI11 app and what runs it once the command line is parsed (its options live in the call).
struct Subcommand {
    CLI::App* app = nullptr;
    std::function<ExitStatus()> run;
};

Subcommand add_run(CLI::App& app, const std::string& command_line)
{
    auto run = std::make_shared<RunOptions>();
    auto seed = std::make_shared<std::uint64_t>(0);
    run->command_line = command_line;
    auto* cmd = app.add_subcommand("run", "Run a scene given in TOML (see docs/scenes.md)");
    cmd->add_option("scene", run->scene_file, "Scene file (TOML); required unless --resume");
    add_repeatable(cmd, "--set", run->overrides, "Override a key: --set time.safety=0.2 (repeatable)");
    auto* seed_opt = cmd->add_option("--seed", *seed, "Random seed (replaces scene.seed)")->check(kSeed);
    cmd->add_option("--out", run->out, "Run directory to create (default runs/<name>-seed<seed>); must not exist")
        ->check(kNonEmpty);
    cmd->add_flag("--quiet", run->quiet, "No progress lines");
    cmd->add_option("--resume", run->resume,
                    "Continue the run in this run directory from its newest good checkpoint (no scene file)")
        ->check(kNonEmpty);
    return {cmd, [run, seed, seed_opt] {
                if (*seed_opt) run->seed = *seed;
                if (run->scene_file.empty() && run->resume.empty()) {
                    std::fprintf(stderr,
                                 "stratadem run: error: scene is required (a scene file, or --resume RUN_DIR)\n");
                    return ExitStatus::bad_input;
                }
                return run_command(*run);
            }};
}

Subcommand add_render(CLI::App& app)
{
    auto render = std::make_shared<RenderCommandOptions>();
    auto hide_basement = std::make_shared<bool>(false), no_legend = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("render", "Re-render the figures of a run directory from its snapshots");
    cmd->add_option("run_dir", render->run_dir, "Run directory (holds snapshots/)")->required();
    cmd->add_flag("--svg", render->svg, "Also write SVG figures");
    cmd->add_flag("--broken-bonds", render->broken_bonds, "Overlay broken bonds");
    cmd->add_flag("--hide-basement", *hide_basement, "Do not draw the basement (kinematic) discs");
    cmd->add_option("--width", render->width_px, "Figure width in pixels (default 1600)");
    cmd->add_option("--out", render->out, "Folder of the figures (default RUN_DIR/figures; created if missing)")
        ->check(kNonEmpty);
    cmd->add_flag("--sea-level", render->sea_level, "Draw the sea level (fault-fold runs), dashed");
    cmd->add_flag("--fault-trace", render->fault_trace, "Draw the basement fault trace (fault-fold runs), dashed");
    cmd->add_flag("--no-legend", *no_legend, "No legend of the packages under the section");
    return {cmd, [render, hide_basement, no_legend] {
                render->basement = !*hide_basement;
                render->legend = !*no_legend;
                return render_run_directory(*render);
            }};
}

Subcommand add_analyse(CLI::App& app)
{
    auto analyse = std::make_shared<AnalyseOptions>();
    auto* cmd = app.add_subcommand("analyse", "Structural metrics of a fault-fold run (metrics.json, strain maps)");
    cmd->add_option("run_dir", analyse->run_dir, "Run directory (holds frames/ and snapshots/)")->required();
    cmd->add_option("--threshold", analyse->threshold_deg, "Monocline dip threshold, degrees (default 3)");
    cmd->add_option("--breach-persist", analyse->breach_persist,
                    "A breach must persist in this many following entries (default 2: 50 m of slip)");
    cmd->add_option("--breach-min-offset", analyse->breach_min_offset_m,
                    "Least step of the top pregrowth horizon for a breach, m (default: half a layer)");
    cmd->add_option("--breach-torn-depth", analyse->breach_torn_depth_m,
                    "A breach tears every pregrowth layer whose top is less than this below the top "
                    "pregrowth horizon, m (default 200)");
    return {cmd, [analyse] { return analyse_run_directory(*analyse); }};
}

Subcommand add_trishear(CLI::App& app)
{
    auto o = std::make_shared<TrishearOptions>();
    auto* cmd = app.add_subcommand("trishear", "Fit the trishear model to the pregrowth horizons of an analysed "
                                               "fault-fold run (trishear.json, figures; docs/trishear.md)");
    cmd->add_option("run_dir", o->run_dir, "Run directory (holds metrics.json from `stratadem analyse`)")->required();
    cmd->add_option("--at", o->at_slip_m,
                    "Slips to fit, m, comma-separated (default 250,500,750): each at the snapshot nearest it; "
                    "one more than 12.5 m beyond the run's last snapshot is skipped")
        ->delimiter(',');
    cmd->add_flag("--fix-dip", o->fix_dip, "Fix the fault dip to the basement's (default: searched in 60-80 deg)");
    cmd->add_option("--step", o->step_m, "Restoration step during the search, m of slip (default 25)");
    cmd->add_option("--out", o->out, "Folder of trishear.json and figures/ (default RUN_DIR)")->check(kNonEmpty);
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    return {cmd, [o] { return trishear_command(*o); }};
}

Subcommand add_cover_faults(CLI::App& app)
{
    auto o = std::make_shared<CoverFaultsCommandOptions>();
    auto* cmd = app.add_subcommand("cover-faults", "Faults of the pregrowth cover at each snapshot of a fault-fold "
                                                   "run from its incremental strain (cover_faults.json, figure; "
                                                   "docs/metrics.md)");
    cmd->add_option("run_dir", o->run_dir, "Run directory (frames/ and snapshots/ of `stratadem run`)")->required();
    cmd->add_option("--window", o->window_m, "Slip of the incremental strain before each snapshot, m (default 50)");
    cmd->add_option("--min-height", o->min_height_m, "Least vertical extent of a fault trace, m (default 300)");
    cmd->add_option("--max-run-width", o->max_run_width_m,
                    "Widest strained run of a slab that a fault trace crosses, m (default 500)");
    cmd->add_option("--out", o->out, "Folder of cover_faults.json and figures/ (default RUN_DIR)")->check(kNonEmpty);
    cmd->add_flag("--growth", o->growth,
                  "The faults of the growth strata instead of the pregrowth cover (growth_faults.json, "
                  "figures/growth_faults.png)");
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    return {cmd, [o] { return cover_faults_command(*o); }};
}

Subcommand add_interface_slip(CLI::App& app)
{
    auto o = std::make_shared<InterfaceSlipCommandOptions>();
    auto* cmd =
        app.add_subcommand("interface-slip", "Slip on the pregrowth layer interfaces of a fault-fold run from "
                                             "its particle tracks (interface_slip.json, figure; docs/metrics.md)");
    cmd->add_option("run_dir", o->run_dir, "Run directory (frames/ and snapshots/ of `stratadem run`)")->required();
    cmd->add_option("--bin", o->bin_width_m, "Width of the x bins of the profiles, m (default 100)");
    cmd->add_option("--threshold", o->threshold_m,
                    "Least cumulative slip of an interface's slip zone, m (default 1; 1% of the fault slip or 3 x its "
                    "far-field noise if larger)");
    cmd->add_option("--out", o->out, "Folder of interface_slip.json and figures/ (default RUN_DIR)")->check(kNonEmpty);
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    return {cmd, [o] { return interface_slip_command(*o); }};
}

Subcommand add_ensemble(CLI::App& app)
{
    auto ensemble = std::make_shared<EnsembleOptions>();
    auto* cmd = app.add_subcommand("ensemble",
                                   "Run N seeds of a fault-fold scene, analyse them, and write ensemble statistics");
    cmd->add_option("scene", ensemble->scene_file, "Scene file (TOML, with [fault_fold])")->required();
    cmd->add_option("--seeds", ensemble->seeds, "Number of members N (seeds S .. S+N-1)")->required();
    cmd->add_option("--first-seed", ensemble->first_seed, "First seed S (default 1)")->check(kSeed);
    cmd->add_option("-j,--jobs", ensemble->jobs, "Members run at a time (default 1; per rank under mpirun)");
    add_repeatable(cmd, "--set", ensemble->overrides, "Override a key for every member (repeatable)");
    cmd->add_option("--out", ensemble->out, "Ensemble directory (default runs/<name>-ensemble); reused to resume")
        ->check(kNonEmpty);
    cmd->add_option("--wait-timeout", ensemble->wait_timeout_s,
                    "Under mpirun: seconds rank 0 waits for the other ranks (default 172800)");
    cmd->add_flag("--quiet", ensemble->quiet, "No progress lines");
    auto no_trishear = std::make_shared<bool>(false);
    cmd->add_flag("--no-trishear", *no_trishear,
                  "Do not fit the trishear model to the members (default: each analysed member without "
                  "trishear.json is fitted at 250, 500, 750 m of slip where reached; docs/ensembles.md)");
    auto no_interface_slip = std::make_shared<bool>(false);
    cmd->add_flag("--no-interface-slip", *no_interface_slip,
                  "Do not measure the slip on the members' layer interfaces (default: each analysed member without "
                  "interface_slip.json is measured; docs/ensembles.md)");
    auto no_cover_faults = std::make_shared<bool>(false);
    cmd->add_flag("--no-cover-faults", *no_cover_faults,
                  "Do not trace the faults of the members' pregrowth cover (default: each analysed member without "
                  "cover_faults.json is measured; docs/ensembles.md)");
    return {cmd, [ensemble, no_trishear, no_interface_slip, no_cover_faults] {
                ensemble->trishear = !*no_trishear;
                ensemble->interface_slip = !*no_interface_slip;
                ensemble->cover_faults = !*no_cover_faults;
                return ensemble_command(*ensemble);
            }};
}

Subcommand add_lab(CLI::App& app, const std::string& command_line)
{
    auto lab = std::make_shared<LabOptions>();
    auto seed = std::make_shared<std::uint64_t>(0);
    auto seed_opts = std::make_shared<std::vector<CLI::Option*>>();
    lab->command_line = command_line;
    auto* cmd =
        app.add_subcommand("lab", "Virtual rock laboratory: tests of a material and calibration (docs/calibration.md)");
    cmd->require_subcommand(1);
    auto lab_test = [&](const char* name, const char* help) {
        auto* c = cmd->add_subcommand(name, help);
        c->add_option("scene", lab->scene_file, "Scene file with a [lab] table (TOML)")->required();
        add_repeatable(c, "--set", lab->overrides, "Override a key: --set lab.resolution=coarse (repeatable)");
        seed_opts->push_back(c->add_option("--seed", *seed, "First packing seed (replaces scene.seed)")->check(kSeed));
        c->add_option("--seeds", lab->seeds, "Number of packing seeds (default 1; calibrate: 3)");
        c->add_option("--out", lab->out, "Output directory (default runs/lab-<name>-<test>); must not exist")
            ->check(kNonEmpty);
        c->add_flag("--quiet", lab->quiet, "No progress lines");
        c->callback([lab, name] { lab->test = name; });
        return c;
    };
    lab_test("ucs", "Unconfined compression: stress-strain curve, Young's modulus, UCS, broken bonds");
    lab_test("biaxial", "Biaxial tests at lab.confining stresses (servo walls) and their Mohr-Coulomb fit");
    lab_test("repose", "Angle of repose of a collapsed column of the unbonded material");
    auto* cal_cmd = lab_test("calibrate", "Search micro-parameters to hit bulk targets (mean over seeds; NLopt)");
    cal_cmd->add_option("--material", lab->material, "Material to calibrate (default lab.material)");
    add_repeatable(cal_cmd, "--target", lab->targets,
                   "Bulk target key=value: E (Pa), ucs (Pa), phi (degrees), c (Pa); repeatable")
        ->required();
    add_repeatable(cal_cmd, "--vary", lab->vary,
                   "Micro-parameter to search (kn, ks, eps_b, mu, c0; repeatable; default one per target)");
    cal_cmd->add_option("--tolerance", lab->tolerance, "Relative error every target must reach (default 0.03)");
    cal_cmd->add_option("--max-evals", lab->max_evals, "Evaluations at most (default 20)");
    return {cmd, [lab, seed, seed_opts] {
                for (auto* opt : *seed_opts)
                    if (*opt) lab->seed = *seed;
                return lab_command(*lab);
            }};
}

Subcommand add_study_stability(CLI::App* study)
{
    auto stability = std::make_shared<StudyStabilityOptions>();
    auto* cmd =
        study->add_subcommand("stability", "Stiff and extreme cases, each checked against its expected outcome");
    cmd->add_option("--out", stability->out,
                    "Output folder: stability.md, .json, .csv, cases/ (default runs/stability-study)")
        ->check(kNonEmpty);
    cmd->add_option("--doc", stability->doc, "Also write the table into this Markdown file, between its marker lines")
        ->check(kNonEmpty);
    cmd->add_option("--scenes", stability->scenes, "Folder of the case scenes (default experiments/stability)")
        ->check(kNonEmpty);
    add_repeatable(cmd, "--only", stability->only, "Run only these cases (repeatable)");
    cmd->add_flag("--list", stability->list, "List the cases and their expected outcomes");
    cmd->add_option("--time-scale", stability->time_scale, "Multiply every case's wall-time limit (default 1)");
    cmd->add_option("--run-case", stability->run_case, "(internal) run one case in this process")->group("");
    cmd->add_option("--case-dir", stability->case_dir, "(internal) folder of that case")->group("");
    return {cmd, [stability] { return study_stability_command(*stability); }};
}

Subcommand add_study_error_time(CLI::App* study)
{
    auto e = std::make_shared<StudyErrorTimeOptions>();
    auto* cmd = study->add_subcommand("error-vs-time", "Error of each resolution x slip rate x safety level against "
                                                       "the finest, slowest, per wall time (docs/error-vs-time.md)");
    cmd->add_option("scene", e->scene_file, "Scene file (TOML, with [fault_fold])")->required();
    cmd->add_option("--levels", e->levels,
                    "Levels RES:RATE[:SAFETY[:ESTIMATE[:SETTLE]]]: coarse|medium|paper, slip rate m/s, time-step "
                    "safety, time.estimate global|local, growth settle s (each default the scene's)")
        ->required()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("--reference", e->reference, "Reference level (default: finest, slowest, smallest safety)");
    cmd->add_option("--seeds", e->seeds, "Members per level (default 3)");
    cmd->add_option("--first-seed", e->first_seed, "First seed (default 1)")->check(kSeed);
    cmd->add_option("-j,--jobs", e->jobs, "Members run at a time (default 1)");
    add_repeatable(cmd, "--set", e->overrides,
                   "Override a key for every member, e.g. fault_fold.slip=500 (m; repeatable)");
    add_repeatable(cmd, "--metric", e->metrics, "Compare only these: KEY (summary) or KEY@SLIP (m; repeatable)");
    cmd->add_option("--tolerance", e->tolerance,
                    "Also allow this fraction of |reference mean| (default 0: noise floor only)");
    cmd->add_option("--noise-factor", e->noise_factor, "Allowance in reference sds (default 1)");
    cmd->add_option("--out", e->out, "Study folder (default runs/<name>-error-vs-time); reused to resume")
        ->check(kNonEmpty);
    cmd->add_option("--doc", e->doc, "Also write the tables into this Markdown file, between its marker lines")
        ->check(kNonEmpty);
    cmd->add_flag("--report-only", e->report_only, "Run nothing: compare the ensembles already in --out");
    add_repeatable(cmd, "--ensemble", e->ensembles,
                   "With --report-only: LEVEL=DIR reads the level's ensemble from DIR (an ensemble folder, or one "
                   "kept in docs/ensembles/data) instead of --out (repeatable)");
    cmd->add_flag("--quiet", e->quiet, "No progress lines");
    return {cmd, [e] { return study_error_time_command(*e); }};
}

//! Kokkos started with its own options; the subcommand given parsed and run.
ExitStatus parse_and_run(int argc_all, char** argv_all)
{
    std::string command_line;
    for (int i = 0; i < argc_all; ++i) command_line += (i ? " " : "") + std::string(argv_all[i]);
    std::vector<char*> kokkos_args;
    std::vector<char*> args = split_kokkos_options(argc_all, argv_all, kokkos_args);
    bool kokkos_help = false;
    for (char* a : kokkos_args) kokkos_help = kokkos_help || std::string(a) == "--kokkos-help";
    int kokkos_argc = static_cast<int>(kokkos_args.size());
    kokkos_args.push_back(nullptr);
    Kokkos::ScopeGuard kokkos(kokkos_argc, kokkos_args.data());
    if (kokkos_help) return ExitStatus::done;  // Kokkos printed its options
    int argc = static_cast<int>(args.size());
    args.push_back(nullptr);
    char** argv = args.data();
    if (argc > 1 && !known_subcommand_or_option(argv[1])) {
        std::string list;
        for (const char* s : kSubcommands) list += std::string(list.empty() ? "" : ", ") + s;
        std::fprintf(stderr, "stratadem: error: unknown subcommand '%s' (the subcommands are %s; see --help)\n",
                     argv[1], list.c_str());
        return ExitStatus::bad_input;
    }

    CLI::App app{"stratadem: 2D lattice-solid DEM for structural geology (Hardy 2019 fault-propagation folds)"};
    app.require_subcommand(1);
    {
        const Provenance p = make_provenance(0, "", "", "");
        app.set_version_flag("--version", "stratadem " + p.git_revision + ", Kokkos " + p.kokkos_version + " (" +
                                              p.kokkos_backend + ", threads: " + std::to_string(p.threads) + ")");
    }
    std::vector<Subcommand> subcommands{add_run(app, command_line), add_render(app),           add_analyse(app),
                                        add_trishear(app),          add_interface_slip(app),   add_cover_faults(app),
                                        add_ensemble(app),          add_lab(app, command_line)};
    auto* study = app.add_subcommand("study", "Studies of the engine itself (docs/stability.md)");
    study->require_subcommand(1);
    subcommands.push_back(add_study_stability(study));
    subcommands.push_back(add_study_error_time(study));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? ExitStatus::done : ExitStatus::bad_input;
    }
    for (const Subcommand& s : subcommands)
        if (*s.app) return s.run();
    return ExitStatus::bad_input;
}

}  // namespace

int cli_main(int argc, char** argv)
{
    die_with_parent_if_asked();  // an ensemble's member: before Kokkos starts any thread
    return exit_code(parse_and_run(argc, argv));
}

}  // namespace stratadem
