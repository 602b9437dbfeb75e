// The stability guard names the step, the particle and the cause: a particle leaving guard.domain,
// a non-finite state, a runaway; guard.domain reads, round-trips and is refused when malformed.
#include "../support/engine_fixtures.hpp"
#include "core/spec/config_error.hpp"
#include "core/scene/scene_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>
#include <string>

using namespace stratadem;
using namespace stratadem::testing;

namespace {

//! One free disc (id 0) and one kinematic disc (id 1) far below the box, with gravity.
Engine falling_disc(const DomainBox& box)
{
    HostState h = make_particles({{0.0, 0.0, 1.0}, {0.0, -500.0, 1.0}}, {2500.0});
    h.body(1) = 0;  // kinematic: outside the box, but not checked
    EngineParams p = quiet_params(1e-3);
    p.gy = -9.81;
    p.guard_every = 50;
    p.guard_domain = box;
    return Engine(p, h, one_rule(1e6), 1, {}, {Body{}});
}

std::string guard_message(Engine& e, long steps)
{
    try {
        e.run(steps);
    } catch (const GuardError& err) {
        return err.what();
    }
    return "";
}

}  // namespace

TEST(GuardMessages, LeavingTheDomainNamesStepParticleAndPosition)
{
    Engine e = falling_disc({-10.0, -10.0, 10.0, 10.0});
    // falls 10 m after sqrt(2 * 10 / 9.81) = 1.43 s = 1428 steps; the guard looks every 50 steps
    const std::string msg = guard_message(e, 5000);
    ASSERT_FALSE(msg.empty()) << "the disc left the domain without the guard stopping the run";
    EXPECT_EQ(e.step_count(), 1450);
    EXPECT_NE(msg.find("at step 1450"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle id 0 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("left the domain"), std::string::npos) << msg;
    EXPECT_TRUE(std::regex_search(msg, std::regex("at \\(0, -10\\.[0-9]+\\) m"))) << msg;
    EXPECT_NE(msg.find("[-10, -10, 10, 10]"), std::string::npos) << msg;
}

TEST(GuardMessages, NoDomainByDefault)
{
    Engine e = falling_disc({});
    EXPECT_EQ(first_outside(e.state(), DomainBox{}), -1);
    EXPECT_EQ(guard_message(e, 3000), "");
    EXPECT_EQ(e.step_count(), 3000);
}

TEST(GuardMessages, NonFiniteStateNamesStepAndParticle)
{
    HostState h = make_particles({{0.0, 0.0, 1.0}, {3.0, 0.0, 1.0}, {6.0, 0.0, 1.0}}, {2500.0});
    h.v(2, 0) = std::numeric_limits<double>::quiet_NaN();
    h.id(2) = 42;
    EngineParams p = quiet_params(1e-3);
    p.guard_every = 10;
    Engine e(p, h, one_rule(1e6), 1, {}, {});
    const std::string msg = guard_message(e, 100);
    ASSERT_FALSE(msg.empty()) << "a NaN velocity ran 100 steps unnoticed";
    EXPECT_NE(msg.find("at step 10 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle id 42 "), std::string::npos) << msg;
}

TEST(GuardMessages, RunawayNamesTheSpeedLimit)
{
    HostState h = make_particles({{0.0, 0.0, 1.0}}, {2500.0});
    h.v(0, 1) = 5.0;
    EngineParams p = quiet_params(1e-3);
    p.guard_max_speed = 2.0;
    p.guard_every = 7;
    Engine e(p, h, one_rule(1e6), 1, {}, {});
    const std::string msg = guard_message(e, 100);
    EXPECT_NE(msg.find("at step 7 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("runaway"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle id 0 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("guard.max_speed = 2"), std::string::npos) << msg;
}

namespace {
const char* kScene = R"(
[scene]
name = "g"
[[material]]
name = "m"
[particles]
source = "hex"
[particles.hex]
rows = 1
cols = 1
radius = 1.0
material = "m"
)";
}  // namespace

TEST(GuardMessages, DomainKeyReadsRoundTripsAndRefusesBadValues)
{
    const SceneSpec none = parse_scene(kScene, "s.toml");
    EXPECT_FALSE(none.guard.domain_x1 > none.guard.domain_x0);
    EXPECT_NE(none.resolved_toml.find("domain = \"none\""), std::string::npos);
    const SceneSpec box = parse_scene(std::string(kScene) + "[guard]\ndomain = [-5, -6, 7, 8.5]\n", "s.toml");
    EXPECT_EQ(box.guard.domain_x0, -5.0);
    EXPECT_EQ(box.guard.domain_y0, -6.0);
    EXPECT_EQ(box.guard.domain_x1, 7.0);
    EXPECT_EQ(box.guard.domain_y1, 8.5);
    const SceneSpec again = parse_scene(box.resolved_toml, "resolved.toml");
    EXPECT_EQ(again.resolved_toml, box.resolved_toml);
    EXPECT_EQ(again.guard.domain_y1, 8.5);
    for (const char* bad : {"domain = \"auto\"", "domain = [0, 0, 1]", "domain = [1, 0, 0, 1]", "domain = 3"}) {
        try {
            parse_scene(std::string(kScene) + "[guard]\n" + bad + "\n", "s.toml");
            ADD_FAILURE() << bad << " was accepted";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("guard.domain"), std::string::npos) << e.what();
        }
    }
}
