// The extensometer of a rock test (experiments/rocklab/gauge.hpp): the top and bottom sets are chosen by
// permanent id among the free particles; a kinematic (platen) particle whose id is larger than every free
// one's belongs to neither set. Before the fix the group table was sized by the free ids only and read at
// every particle's id, past its end (a heap overflow under the asan preset).
#include "experiments/rocklab/gauge.hpp"

#include "kernels/particles.hpp"

#include <gtest/gtest.h>

namespace stratadem {
namespace {

TEST(LabGauge, KinematicParticleWithALargerIdIsInNeitherSet)
{
    // four free discs at heights 0, 1, 9, 10 m and a kinematic one above them with id 1000
    std::vector<Disc> discs{{0.0, 0.0, 0.4}, {1.0, 1.0, 0.4}, {2.0, 9.0, 0.4}, {3.0, 10.0, 0.4}, {4.0, 20.0, 0.4}};
    HostState h = make_particles(discs, {2500.0});
    h.body(4) = 0;
    h.id(4) = 1000;
    State s;
    s.resize(h.n);
    from_host(h, s);
    const GaugeParticles gauge(s, 0.2);  // bottom: y <= 2 m, top: y >= 8 m, of the free discs
    EXPECT_DOUBLE_EQ(gauge.length(s), 9.5 - 0.5);
}

}  // namespace
}  // namespace stratadem
