// The checkpoint keys of [output]: defaults, SI ranges, the round trip through the resolved TOML,
// and each refused in the kind of scene it does not belong to (slip in fault-fold scenes only,
// model time in the others).
#include "core/spec/config_error.hpp"
#include "core/scene/scene_reader.hpp"
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <string>

namespace stratadem {
namespace {

const std::string kBlock = "tests/data/restart_block.toml";
const std::string kFaultFold = "experiments/fault_fold/flexural_slip_weak_growth.toml";

std::string error_of(const std::string& scene, const std::string& set)
{
    try {
        read_scene(testing::source_path(scene), {set});
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(CheckpointKeys, DefaultsAndRoundTrip)
{
    const SceneSpec g = read_scene(testing::source_path(kBlock));
    EXPECT_EQ(g.output.checkpoint_every_time, 0.0);
    EXPECT_EQ(g.output.checkpoint_every_wall, 1800.0);
    const SceneSpec f = read_scene(testing::source_path(kFaultFold));
    EXPECT_EQ(f.output.checkpoint_every_slip, 250.0);
    EXPECT_EQ(f.output.checkpoint_every_wall, 1800.0);

    const SceneSpec s = read_scene(testing::source_path(kBlock),
                                   {"output.checkpoint_every_time=0.1", "output.checkpoint_every_wall=60"});
    EXPECT_EQ(s.output.checkpoint_every_time, 0.1);
    const SceneSpec back = parse_scene(s.resolved_toml, "resolved.toml");
    EXPECT_EQ(back.output.checkpoint_every_time, 0.1);
    EXPECT_EQ(back.output.checkpoint_every_wall, 60.0);
    EXPECT_EQ(back.resolved_toml, s.resolved_toml);
    const SceneSpec ff = read_scene(testing::source_path(kFaultFold), {"output.checkpoint_every_slip=12.5"});
    EXPECT_EQ(parse_scene(ff.resolved_toml, "resolved.toml").output.checkpoint_every_slip, 12.5);
}

TEST(CheckpointKeys, BadValuesAndMisplacedKeysAreRefused)
{
    std::string e = error_of(kBlock, "output.checkpoint_every_time=-1");
    EXPECT_NE(e.find("output.checkpoint_every_time"), std::string::npos) << e;
    EXPECT_NE(e.find("s of model time"), std::string::npos) << e;
    e = error_of(kFaultFold, "output.checkpoint_every_wall=\"soon\"");
    EXPECT_NE(e.find("output.checkpoint_every_wall"), std::string::npos) << e;
    e = error_of(kBlock, "output.checkpoint_every_slip=10");
    EXPECT_NE(e.find("output.checkpoint_every_slip"), std::string::npos) << e;
    EXPECT_NE(e.find("[fault_fold] scenes only"), std::string::npos) << e;
    e = error_of(kFaultFold, "output.checkpoint_every_time=10");
    EXPECT_NE(e.find("output.checkpoint_every_time"), std::string::npos) << e;
    EXPECT_NE(e.find("checkpoint_every_slip"), std::string::npos) << e;
}

}  // namespace
}  // namespace stratadem
