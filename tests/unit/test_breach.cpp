// The breaching displacement (repro/breach.*): a clean step breaches where it appears; a transient step
// (one frame, or short flickers of a noisy horizon), a step smaller than the minimum offset, a
// contact-graph split without a step and a step of a layer draped over the fault without a tear do not count; the end
// of the run, snapshots, and persist = 0 (the unguarded criterion).
#include "repro/breach.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace stratadem {
namespace {

//! Entries every 25 m; '1' = offset, the cover torn through and the top horizon stepped by `jump`; 'j' =
//! offset by a `jump` step but not torn (a layer draped continuously over a steep limb); 'c' = the top
//! layer torn and stepped but the layer below it not (a crack in a thin top layer); 'd' = torn through with
//! a small step; '0' = continuous; every 10th entry is a snapshot.
std::vector<BreachSample> samples(const std::string& pattern, double jump = 300.0)
{
    std::vector<BreachSample> out;
    for (std::size_t k = 0; k < pattern.size(); ++k) {
        const char c = pattern[k];
        BreachSample b;
        b.slip_m = 25.0 * k;
        b.snapshot = k % 10 == 0;
        b.offset = c != '0';
        b.disconnected = c == '1' || c == 'd' || c == 'c';
        b.ends_apart = b.disconnected;
        b.torn_through = c == '1' || c == 'd';
        b.jump_m = c == '1' || c == 'j' || c == 'c' ? jump : 20.0;
        out.push_back(b);
    }
    return out;
}

BreachCriterion criterion(double min_offset = 110.0, int persist = 2)
{
    BreachCriterion c;
    c.min_offset_m = min_offset;
    c.persist = persist;
    return c;
}

TEST(Breach, CleanStepBreachesWhereItAppears)
{
    const BreachResult r = find_breach(samples("000011111111111111111111"), criterion());
    EXPECT_EQ(r.index, 4);
    EXPECT_DOUBLE_EQ(r.slip_m, 100.0);
    EXPECT_DOUBLE_EQ(r.first_offset_m, 100.0);
    EXPECT_DOUBLE_EQ(r.slip_snapshots_m, 250.0);  // entry 10, the first snapshot after it
    EXPECT_DOUBLE_EQ(r.split_slip_m, 100.0);      // a cut through the layer tears it
    EXPECT_DOUBLE_EQ(r.untorn_step_slip_m, 100.0);
    ASSERT_EQ(r.evidence.size(), 24u);
    EXPECT_FALSE(r.evidence[3]);
    EXPECT_TRUE(r.evidence[4]);
}

TEST(Breach, TransientStepDoesNotCount)
{
    // a one-frame step at 75 m (the false positive), and flickers of two frames, before the real breach
    const BreachResult r = find_breach(samples("000100011000110000111111"), criterion());
    EXPECT_DOUBLE_EQ(r.first_offset_m, 75.0);  // the unguarded criterion fires on the transient
    EXPECT_EQ(r.index, 18);
    EXPECT_DOUBLE_EQ(r.slip_m, 450.0);
    EXPECT_DOUBLE_EQ(r.slip_snapshots_m, 500.0);
    // with one entry of persistence the two-frame flickers would count, with none the transient
    EXPECT_DOUBLE_EQ(find_breach(samples("000100011000110000111111"), criterion(110, 1)).slip_m, 175.0);
    EXPECT_DOUBLE_EQ(find_breach(samples("000100011000110000111111"), criterion(110, 0)).slip_m, 75.0);
}

TEST(Breach, SmallStepOrSplitWithoutAStepDoesNotCount)
{
    // a persistent step of 60 m (noise-sized at coarse resolution) is below half a 220 m layer
    BreachResult r = find_breach(samples("000011111111", 60.0), criterion());
    EXPECT_EQ(r.index, -1);
    EXPECT_TRUE(std::isnan(r.slip_m));
    EXPECT_TRUE(std::isnan(r.slip_snapshots_m));
    EXPECT_DOUBLE_EQ(r.first_offset_m, 100.0);
    EXPECT_DOUBLE_EQ(find_breach(samples("000011111111", 60.0), criterion(50.0)).slip_m, 100.0);
    // a contact-graph split with a 20 m step: reported as a split, not as a breach
    r = find_breach(samples("00dddddddd11111"), criterion());
    EXPECT_DOUBLE_EQ(r.split_slip_m, 50.0);
    EXPECT_DOUBLE_EQ(r.slip_m, 250.0);
}

TEST(Breach, DrapeIsNotABreach)
{
    // a layer draped over the fault steps by a fault's amount between bins but is not torn: no breach
    // until it tears; the criterion without the tear guard fires on the drape
    const BreachResult r = find_breach(samples("000jjjjjjjj1111"), criterion());
    EXPECT_DOUBLE_EQ(r.slip_m, 275.0);
    EXPECT_DOUBLE_EQ(r.untorn_step_slip_m, 75.0);
    EXPECT_TRUE(std::isnan(find_breach(samples("000jjjjjjjjjjjj"), criterion()).slip_m));
    EXPECT_FALSE(r.evidence[5]);
    EXPECT_TRUE(r.evidence[11]);
}

TEST(Breach, CrackInTheTopLayerIsNotABreach)
{
    // the top layer alone torn and stepped (a crack over a layer that drapes): no breach until the tear
    // reaches down; the first tear guard (top layer alone) fires on the crack
    const BreachResult r = find_breach(samples("00ccccccc1111"), criterion());
    EXPECT_DOUBLE_EQ(r.slip_m, 225.0);
    EXPECT_DOUBLE_EQ(r.torn_top_slip_m, 50.0);
    EXPECT_DOUBLE_EQ(r.untorn_step_slip_m, 50.0);
    EXPECT_DOUBLE_EQ(r.split_slip_m, 50.0);
}

TEST(Breach, EndOfRun)
{
    EXPECT_EQ(find_breach(samples("0000000001"), criterion()).index, -1);  // nothing follows: unconfirmed
    EXPECT_EQ(find_breach(samples("0000000011"), criterion()).index, 8);   // the one entry left agrees
    EXPECT_EQ(find_breach(samples("0000000001"), criterion(110, 0)).index, 9);
    EXPECT_EQ(find_breach({}, criterion()).index, -1);
}

TEST(Breach, FirstPersistentFlag)
{
    const std::vector<bool> f{false, true, true, false, true, true, true};
    EXPECT_EQ(first_persistent(f, 2), 4);  // entry 1 holds for one entry only
    EXPECT_EQ(first_persistent(f, 1), 1);
    EXPECT_EQ(first_persistent(f, 0), 1);
    EXPECT_EQ(first_persistent({false, false, true}, 2), -1);  // nothing follows the last entry
    EXPECT_EQ(first_persistent({}, 2), -1);
}

}  // namespace
}  // namespace stratadem
