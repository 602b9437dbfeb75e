// `stratadem study stability` on a quick subset of its cases (the full matrix is in
// docs/stability.md), and the check of an expected outcome, which must be able to fail.
#include "../support/scene_helpers.hpp"
#include "experiments/runtime/exit_status.hpp"
#include "experiments/studies/stability_cases.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <set>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

const StabilityCase& case_named(const std::vector<StabilityCase>& cs, const std::string& name)
{
    for (const auto& c : cs)
        if (c.name == name) return c;
    throw std::runtime_error("no case " + name);
}

}  // namespace

TEST(StabilityStudy, QuickSubsetPassesAndWritesTheTable)
{
    TempDir tmp("stratadem-stability");
    const std::vector<std::string> quick = {
        "dt_1.0",       "dt_1.2_safety", "dt_1.2_explicit",   "dt_1.2_forced_chain",          "overlap_50pct",
        "bond_cascade", "leave_domain",  "large_coordinates", "section_narrower_than_element"};
    std::vector<std::string> args = {"study",    "stability",
                                     "--out",    tmp / "out",
                                     "--scenes", std::string(STRATADEM_SOURCE_DIR) + "/experiments/stability"};
    for (const auto& q : quick) {
        args.push_back("--only");
        args.push_back(q);
    }
    const int status = run_stratadem(args, tmp / "log.txt");
    std::ifstream log(tmp / "log.txt");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_EQ(status, 0) << text;
    std::ifstream in(tmp / "out/stability.json");
    ASSERT_TRUE(in) << text;
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_EQ(j.size(), quick.size());
    std::set<std::string> seen;
    for (const auto& r : j) {
        seen.insert(r["name"].get<std::string>());
        EXPECT_TRUE(r["pass"].get<bool>()) << r["name"] << ": " << r["verdict"] << " / " << r["message"];
    }
    EXPECT_EQ(seen, std::set<std::string>(quick.begin(), quick.end()));
    std::ifstream md(tmp / "out/stability.md");
    const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(table.find("| `leave_domain` |"), std::string::npos) << table;
    EXPECT_NE(table.find("9 of 9 cases pass"), std::string::npos) << table;
}

TEST(StabilityStudy, DocTableIsSplicedBetweenTheMarkers)
{
    TempDir tmp("stratadem-stability");
    const std::string doc = tmp / "doc.md";
    std::ofstream(doc)
        << "# Title\n\nbefore\n\n<!-- stability-table:begin (written by stratadem study stability) -->\nold\n"
           "<!-- stability-table:end -->\n\nafter\n";
    const int status =
        run_stratadem({"study", "stability", "--out", tmp / "out", "--doc", doc, "--only", "dt_1.2_safety", "--scenes",
                       std::string(STRATADEM_SOURCE_DIR) + "/experiments/stability"});
    EXPECT_EQ(status, 0);
    std::ifstream in(doc);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("old\n"), std::string::npos) << text;
    EXPECT_NE(text.find("before"), std::string::npos);
    EXPECT_NE(text.find("after"), std::string::npos);
    EXPECT_NE(text.find("| `dt_1.2_safety` |"), std::string::npos) << text;
}

TEST(StabilityStudy, TheCheckFailsWhenTheOutcomeIsNotTheExpectedOne)
{
    const auto cs = stability_cases();
    {  // a guard case that ran through, or whose message does not name the particle
        const StabilityCase& c = case_named(cs, "leave_domain");
        CaseResult r;
        r.outcome = "stable";
        judge(c, r);
        EXPECT_FALSE(r.pass);
        r.outcome = "guard";
        r.exit_status = exit_code(ExitStatus::guard);
        r.message = "stability guard at step 300 (t = 1 s): something left the domain";
        judge(c, r);
        EXPECT_FALSE(r.pass) << "no particle named";
        r.message = "stability guard at step 300 (t = 1 s): particle id 3 at (0, -101) m left the domain";
        judge(c, r);
        EXPECT_TRUE(r.pass) << r.verdict;
    }
    {  // a stable case whose energy grew, or that hung
        const StabilityCase& c = case_named(cs, "zero_damping_long");
        CaseResult r;
        r.outcome = "stable";
        r.energy = true;
        r.e0 = 100;
        r.e_scale = 1000;
        r.e_max = 100.5;
        r.e_end = 100.2;
        judge(c, r);
        EXPECT_TRUE(r.pass) << r.verdict;
        r.e_end = r.e_max = 120;
        judge(c, r);
        EXPECT_FALSE(r.pass);
        r.outcome = "timeout";
        judge(c, r);
        EXPECT_FALSE(r.pass);
    }
    {  // a refusal must name the key and leave no run directory
        const StabilityCase& c = case_named(cs, "dt_1.2_explicit");
        CaseResult r;
        r.outcome = "refused";
        r.exit_status = exit_code(ExitStatus::bad_input);
        r.message = "s.toml: key 'time.dt' = 0.0137: expected at most the critical time step";
        judge(c, r);
        EXPECT_TRUE(r.pass) << r.verdict;
        r.run_directory_left = true;
        judge(c, r);
        EXPECT_FALSE(r.pass);
    }
    {  // an onset scan must land within 10% of its reference
        const StabilityCase& c = case_named(cs, "onset_chain");
        CaseResult r;
        r.outcome = "stable";
        r.onset_stable = 1.0;
        r.onset_unstable = 1.001;
        judge(c, r);
        EXPECT_TRUE(r.pass) << r.verdict;
        r.onset_stable = 1.2;
        r.onset_unstable = 1.201;
        judge(c, r);
        EXPECT_FALSE(r.pass);
    }
    {  // a margin case: 0.9 x bounded, each factor above the onset stopped by the guard, each one below it stable
        const StabilityCase& c = case_named(cs, "local_chain");
        CaseResult r;
        r.outcome = "stable";
        r.onset_stable = 1.001;
        r.onset_unstable = 1.0013;
        r.dt_critical = r.dt_global = r.dt_power = 1.0;
        const std::string guard =
            "stability guard at step 10 (t = 1 s): runaway kinetic energy: particle id 8 at (1, 0) m";
        for (double f : c.margin_factors) r.margin.push_back({f, f < 1 ? "stable" : "guard", f < 1 ? "" : guard, 10});
        judge(c, r);
        EXPECT_TRUE(r.pass) << r.verdict;
        r.margin[1].outcome = "stable";  // 1.1 x ran through although above the onset
        judge(c, r);
        EXPECT_FALSE(r.pass);
        r.margin[1].outcome = "guard";
        r.margin[0].outcome = "guard";  // 0.9 x stopped
        judge(c, r);
        EXPECT_FALSE(r.pass);
        r.margin[0].outcome = "stable";
        r.onset_stable = 0.95;  // unstable below the estimate
        judge(c, r);
        EXPECT_FALSE(r.pass);
    }
}
