#include "experiments/studies/stability_cases.hpp"

#include "experiments/runtime/exit_status.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <regex>

namespace stratadem {
namespace {

StabilityCase stable_case(std::string name, std::string scene, std::vector<std::string> overrides, std::string setting)
{
    StabilityCase c;
    c.name = std::move(name);
    c.scene = std::move(scene);
    c.overrides = std::move(overrides);
    c.setting = std::move(setting);
    c.expected = "stable, energy never above its start by 2% of the energy moved";
    return c;
}

StabilityCase stopped_case(std::string name, std::string scene, std::vector<std::string> overrides, std::string setting,
                           Expect expect, std::string mention)
{
    StabilityCase c;
    c.name = std::move(name);
    c.scene = std::move(scene);
    c.overrides = std::move(overrides);
    c.setting = std::move(setting);
    c.mode = CaseMode::command;
    c.expect = expect;
    c.must_mention = mention;
    c.expected = expect == Expect::refused ? "refused before the run (exit 2, no run directory), naming " + mention
                                           : "stopped by the guard (exit 3) naming step, particle id and " + mention;
    return c;
}

std::string fmt(const char* f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

std::vector<StabilityCase> stability_cases()
{
    std::vector<StabilityCase> cs;
    const std::string hex = "hex_block_on_floor.toml";
    cs.push_back(stable_case("stiff_x1000", hex, {"material[0].kn=2e12"}, "kn = 2e12 N/m (x1000), dt auto"));
    for (double f : {0.5, 0.9, 1.0})
        cs.push_back(stable_case("dt_" + fmt("%.1f", f), hex, {"time.safety=" + fmt("%.1f", f)},
                                 "dt = " + fmt("%.1f", f) + " x critical estimate (time.safety)"));
    cs.push_back(
        stopped_case("dt_1.2_safety", hex, {"time.safety=1.2"}, "time.safety = 1.2", Expect::refused, "time.safety"));
    {
        StabilityCase c =
            stopped_case("dt_1.2_explicit", hex, {}, "time.dt = 1.2 x critical estimate", Expect::refused, "time.dt");
        c.dt_explicit_factor = 1.2;
        cs.push_back(c);
    }
    {
        StabilityCase c = stable_case("dt_1.2_forced_hex", hex, {},
                                      "dt = 1.2 x estimate forced past the build check (study only), hex lattice");
        c.dt_factor = 1.2;
        c.expected += " (the estimate is sqrt 2 below the hex lattice's true limit)";
        cs.push_back(c);
    }
    {
        StabilityCase c = stopped_case("dt_1.2_forced_chain", "chain_free.toml", {},
                                       "dt = 1.2 x estimate forced past the build check (study only), chain",
                                       Expect::guard, "runaway");
        c.mode = CaseMode::engine;
        c.dt_factor = 1.2;
        c.expected =
            "stopped by the guard naming step, particle id and the runaway (the estimate is exact for a chain)";
        cs.push_back(c);
    }
    {
        StabilityCase c = stable_case("onset_chain", "chain_free.toml", {}, "dt scanned upward, bonded chain of 32");
        c.mode = CaseMode::onset;
        c.onset_reference = 1.0;
        c.onset_reference_text = "the estimate (exact for a chain: 1 / sqrt(k/m))";
        c.expected = "energy blows up within 10% of the estimate";
        cs.push_back(c);
    }
    {
        StabilityCase c = stable_case("onset_hex", "hex_free.toml", {}, "dt scanned upward, bonded hex block 8 x 8");
        c.mode = CaseMode::onset;
        c.onset_reference = std::sqrt(2.0);
        c.onset_reference_text = "the hex lattice's exact bound 2 / sqrt(6 kn/m) = sqrt 2 x estimate";
        c.expected = "energy blows up within 10% of 2 / sqrt(6 kn/m), above the estimate";
        cs.push_back(c);
    }
    const std::vector<std::array<std::string, 3>> margin_scenes{
        {"chain", "chain_free.toml", "bonded chain of 32 (the local estimate is exact for its interior)"},
        {"hex", "hex_free.toml", "bonded hex block 8 x 8 (local = global with ks = 0: sqrt 2 below the lattice)"},
        {"fault_fold", "fault_fold_small.toml", "settled and bonded small coarse fault-fold pack, before faulting"}};
    for (const auto& [name, scene, what] : margin_scenes) {
        StabilityCase c = stable_case("local_" + name, scene, {"time.estimate=local"},
                                      "time.estimate = \"local\": dt scanned upward, then 0.9 x for 1e5 steps and 1.1, "
                                      "1.25, 1.5, 2 x for 3e4 steps with the guard on; " +
                                          what);
        c.mode = CaseMode::margin;
        c.margin_factors = {0.9, 1.1, 1.25, 1.5, 2.0};
        c.expected = "onset at or above the local estimate; 0.9 x bounded for 1e5 steps; each factor above the "
                     "measured onset stopped by the guard naming step, particle id and cause, each one below it stable";
        c.wall_limit_s = 300;
        cs.push_back(c);
    }
    {
        StabilityCase c = stable_case("zero_damping_long", "hex_block_drop.toml", {},
                                      "damping 0, block dropped 20 m, 1,000,000 steps");
        c.max_drift = 0.01;
        c.max_growth = 0.01;
        c.expected = "stable, energy within 1% of its start over the whole run";
        c.wall_limit_s = 120;
        cs.push_back(c);
    }
    cs.push_back(stable_case("radius_ratio_10", "pack_radius_ratio.toml", {}, "pack of radii 1 m and 10 m"));
    cs.push_back(stable_case("radius_ratio_100", "pack_radius_ratio.toml", {"particles.pack.radius_min=0.1"},
                             "pack of radii 0.1 m and 10 m"));
    cs.push_back(
        stable_case("overlap_50pct", "overlap_cluster.toml", {}, "initial overlaps of 50% of the smaller radius"));
    {
        StabilityCase c = stable_case("bond_cascade", "compressed_block.toml", {},
                                      "bonded block released from 5% compression, eps_b = 0.001");
        c.sample_every = 1;
        c.min_broken_fraction = 1.0;
        c.expected = "stable, every bond broken, energy never above its start";
        cs.push_back(c);
    }
    cs.push_back(stopped_case("leave_domain", "escape.toml", {}, "no floor, guard.domain 200 m x 200 m", Expect::guard,
                              "left the domain"));
    {
        StabilityCase c =
            stable_case("slip_rate_x100", "fault_fold_small.toml", {"fault_fold.slip_rate=25", "guard.max_speed=250"},
                        "slip rate 25 m/s (x100), coarse section, 100 m of slip");
        c.mode = CaseMode::command;
        c.expected = "runs to the end, no free speed above 10 x the slip rate (guard.max_speed = 250 m/s)";
        cs.push_back(c);
    }
    {
        StabilityCase c = stable_case("deposit_sliver", "fault_fold_small.toml",
                                      {"fault_fold.slip=8", "fault_fold.growth_interval=0.5", "fault_fold.slip_rate=1"},
                                      "growth every 2 m of slip, 8 m of slip (accommodation < one element)");
        c.mode = CaseMode::command;
        c.expected = "runs to the end; each deposition adds only what fits below sea level";
        cs.push_back(c);
    }
    cs.push_back(stopped_case("section_narrower_than_element", "fault_fold_small.toml", {"fault_fold.width=40"},
                              "fault-fold width 40 m < one element (50-125 m)", Expect::refused, "fault_fold.width"));
    {
        StabilityCase c = stable_case("large_coordinates", "slip_block_offset.toml", {},
                                      "block on a slipping row at (1e6, 1e6) m, slip steps of 1e-3 m");
        c.mode = CaseMode::offset;
        c.reference = "slip_block.toml";
        c.offset = 1e6;
        c.max_offset_error = 1e-6;
        c.max_growth = -1;  // the slipping row does work on the block: its energy is not conserved
        c.expected = "stable, and every particle within 1e-6 m of the same scene at the origin";
        cs.push_back(c);
    }
    return cs;
}

namespace {

//! "" when a refused case was refused as expected (message, exit status, no run directory left), else why not.
std::string refusal_problem(const StabilityCase& c, const CaseResult& r)
{
    if (r.message.find(c.must_mention) == std::string::npos) return "the message does not name " + c.must_mention;
    if (c.mode == CaseMode::command && !status_is(r.exit_status, ExitStatus::bad_input))
        return "exit status " + std::to_string(r.exit_status) + ", not 2";
    if (r.run_directory_left) return "a run directory was left behind";
    return "";
}

//! "" when the guard stopped the case as expected (step, particle and what it names, exit status), else why not.
std::string guard_problem(const StabilityCase& c, const CaseResult& r)
{
    if (!std::regex_search(r.message, std::regex("at step [0-9]+"))) return "the message does not name the step";
    if (!std::regex_search(r.message, std::regex("particle id [0-9]+")))
        return "the message does not name the particle";
    if (r.message.find(c.must_mention) == std::string::npos) return "the message does not name " + c.must_mention;
    if (c.mode == CaseMode::command && !status_is(r.exit_status, ExitStatus::guard))
        return "exit status " + std::to_string(r.exit_status) + ", not 3";
    return "";
}

//! An onset case: the measured onset within its tolerance of the reference, and not below the estimate.
//! Sets `why` or returns the failure.
std::string onset_problem(const StabilityCase& c, const CaseResult& r, std::string& why)
{
    const double f = 0.5 * (r.onset_stable + r.onset_unstable);
    const double err = f / c.onset_reference - 1.0;
    if (!(std::fabs(err) <= c.onset_tolerance))
        return "onset at " + fmt("%.4f", f) + " x estimate, " + fmt("%+.1f%%", 100 * err) + " from " +
               c.onset_reference_text;
    if (!(r.onset_unstable >= 1.0)) return "unstable below the estimate (" + fmt("%.4f", r.onset_unstable) + ")";
    why = "onset " + fmt("%.4f", f) + " x estimate, " + fmt("%+.2f%%", 100 * err) + " from " + c.onset_reference_text;
    return "";
}

//! A margin case: bounded below the onset, every run above it stopped by the guard naming step and particle.
//! Sets `why` or returns the failure.
std::string margin_problem(const StabilityCase& c, const CaseResult& r, std::string& why)
{
    if (!(r.onset_stable >= 1.0)) return "unstable below the estimate (" + fmt("%.4f", r.onset_stable) + ")";
    if (r.margin.size() != c.margin_factors.size()) return "the runs at factors of the estimate are missing";
    const double onset = 0.5 * (r.onset_stable + r.onset_unstable);
    why = "onset " + fmt("%.4f", onset) + " x local estimate = " + fmt("%.4f", onset * r.dt_critical / r.dt_global) +
          " x global = " + fmt("%.4f", onset * r.dt_critical / r.dt_power) + " x power iteration";
    for (std::size_t k = 0; k < r.margin.size(); ++k) {
        const FactorRun& f = r.margin[k];
        const std::string at = fmt("%g x", f.factor);
        const bool caught = f.outcome == "guard" && std::regex_search(f.message, std::regex("at step [0-9]+")) &&
                            std::regex_search(f.message, std::regex("particle id [0-9]+"));
        if (k == 0 || f.factor < r.onset_stable) {
            if (f.outcome != "stable") return at + " (below the onset) " + f.outcome + ": " + f.message;
            why += "; " + at + " bounded for " + std::to_string(f.steps) + " steps";
        } else if (f.factor > r.onset_unstable) {
            if (!caught) return at + " (above the onset) not stopped by the guard naming step and particle: " + f.outcome;
            why += "; " + at + " stopped by the guard at step " + std::to_string(f.steps);
        }
    }
    return "";
}

//! The checks any stable case may carry: energy growth and drift, broken bonds, the offset reference.
//! Extends `why` or returns the failure.
std::string stable_checks_problem(const StabilityCase& c, const CaseResult& r, std::string& why)
{
    if (r.energy && c.max_growth >= 0) {
        if (!(r.growth() <= c.max_growth))
            return "energy grew by " + fmt("%.3g", r.growth()) + " of the energy moved (at most " +
                   fmt("%.3g", c.max_growth) + ")";
        if (c.max_drift >= 0 && !(std::fabs(r.drift()) <= c.max_drift))
            return "energy drift " + fmt("%.3g", r.drift()) + " (at most " + fmt("%.3g", c.max_drift) + ")";
        why = "energy growth " + fmt("%.2g", r.growth()) + ", drift " + fmt("%.2g", r.drift());
    }
    if (c.min_broken_fraction >= 0) {
        const double frac = r.bonds > 0 ? double(r.broken) / r.bonds : 0.0;
        if (!(frac >= c.min_broken_fraction))
            return std::to_string(r.broken) + " of " + std::to_string(r.bonds) + " bonds broken";
        why += std::string(why.empty() ? "" : "; ") + "all " + std::to_string(r.bonds) +
               " bonds broken between steps " + std::to_string(r.first_break_step) + " and " +
               std::to_string(r.all_broken_step);
    }
    if (c.mode == CaseMode::offset) {
        if (!(r.offset_error >= 0 && r.offset_error <= c.max_offset_error))
            return "positions differ from the reference by " + fmt("%.3g", r.offset_error) + " m";
        why += std::string(why.empty() ? "" : "; ") + "largest difference from the scene at the origin " +
               fmt("%.2g", r.offset_error) + " m";
    }
    return "";
}

}  // namespace

void judge(const StabilityCase& c, CaseResult& r)
{
    auto fail = [&](const std::string& why) {
        r.pass = false;
        r.verdict = why;
    };
    r.pass = true;
    if (r.outcome == "timeout" || r.outcome == "crashed" || r.outcome == "failed")
        return fail(r.outcome + ": " + r.message);
    const std::string want =
        c.expect == Expect::stable ? "stable" : (c.expect == Expect::refused ? "refused" : "guard");
    if (r.outcome != want)
        return fail("expected " + want + ", got " + r.outcome + (r.message.empty() ? "" : ": " + r.message));
    if (c.expect == Expect::refused) {
        const std::string problem = refusal_problem(c, r);
        return problem.empty() ? void(r.verdict = "refused, naming " + c.must_mention) : fail(problem);
    }
    if (c.expect == Expect::guard) {
        const std::string problem = guard_problem(c, r);
        return problem.empty() ? void(r.verdict = "stopped by the guard: step, particle, " + c.must_mention)
                               : fail(problem);
    }
    if (c.mode == CaseMode::command && !status_is(r.exit_status, ExitStatus::done))
        return fail("exit status " + std::to_string(r.exit_status));
    std::string why, problem;
    if (c.mode == CaseMode::onset) problem = onset_problem(c, r, why);
    if (problem.empty() && c.mode == CaseMode::margin) problem = margin_problem(c, r, why);
    if (problem.empty()) problem = stable_checks_problem(c, r, why);
    if (!problem.empty()) return fail(problem);
    r.verdict = why.empty() ? "ran to the end" : why;
}

}  // namespace stratadem
