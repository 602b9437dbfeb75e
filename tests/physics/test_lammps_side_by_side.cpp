// Side by side with LAMMPS (docs/performance.md): a small settled pack, frictionless Hooke normal springs, no
// damping, gravity and the bench's three walls, 200 steps in stratadem (Engine) and in LAMMPS (`lmp` on the
// data file of kernels/lammps_export.hpp, with the bench's own input bench/lammps/in.pack). With the same
// physics both give the same trajectories up to rounding (about 1e-8 m here). Skipped when `lmp` is not on PATH
// (Debian's lammps package; .ci/run installs it).
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"
#include "../support/scene_helpers.hpp"

#include "core/geometry/packing.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/engine.hpp"
#include "kernels/lammps_export.hpp"
#include "kernels/particles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace stratadem {
namespace {

using testing::TempDir;

//! The first executable `name` on PATH, or "".
std::string on_path(const std::string& name)
{
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return "";
}

//! One atom of a LAMMPS dump with the columns id mass radius x y vx vy.
struct DumpAtom {
    long id = 0;
    double mass = 0, radius = 0, x = 0, y = 0, vx = 0, vy = 0;
};

std::vector<DumpAtom> read_dump(const std::string& path)
{
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line) && line.rfind("ITEM: ATOMS id mass radius x y vx vy", 0) != 0) {
    }
    std::vector<DumpAtom> atoms;
    for (DumpAtom a; in >> a.id >> a.mass >> a.radius >> a.x >> a.y >> a.vx >> a.vy;) atoms.push_back(a);
    return atoms;
}

constexpr double kKn = 2e9, kDensity = 2500, kRmin = 6.25, kRmax = 15.625;

std::vector<WallSegment> box(double width, double height)
{
    return {WallSegment{0, 0, width, 0, kKn, -1}, WallSegment{0, 0, 0, height, kKn, -1},
            WallSegment{width, 0, width, height, kKn, -1}};
}

EngineParams params(double damping)
{
    EngineParams p;
    p.gx = 0;
    p.gy = -9.81;
    p.damping = damping;
    return p;
}

TEST(LammpsSideBySide, FrictionlessPackAgreesWithLammpsFor200Steps)
{
    const std::string lmp = on_path("lmp");
    if (lmp.empty())
        GTEST_SKIP() << "lmp (LAMMPS) is not on PATH: install Debian's lammps package (apt-get install lammps; "
                        ".ci/run does) to compare with LAMMPS";

    // a ~900-disc pack of the bench's radii in a box 2.5 times wider than high, settled with drag
    const double width = 1000, height = 400;
    Random rng(7);
    const std::vector<Disc> discs = loose_pack(0, 0, width, height, kRmin, kRmax, 4, 0.8, rng);
    const std::vector<PairRule> rules = testing::one_rule(kKn);
    Engine settle(params(0.5), make_particles(discs, {kDensity}), rules, 1, box(width, 3 * height), {});
    const double dt = 0.35 * settle.critical_step(6).dt;
    settle.set_time_step(dt);
    settle.run(10000);
    const HostState start = to_host(settle.state());
    double top = 0;
    for (int i = 0; i < start.n; ++i) top = std::max(top, start.x(i, 1) + start.radius(i));

    // the comparison is only worth something if the discs press on each other and on all three walls
    const auto s = testing::by_id(start);
    int contacts = 0, base = 0, left = 0, right = 0;
    for (int i = 0; i < start.n; ++i) {
        for (int j = i + 1; j < start.n; ++j)
            contacts += std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) < s.r[i] + s.r[j];
        base += s.y[i] < s.r[i];
        left += s.x[i] < s.r[i];
        right += s.x[i] > width - s.r[i];
    }
    ASSERT_GT(start.n, 500);
    ASSERT_GT(contacts, start.n) << "the pack is not dense";
    ASSERT_GT(base * left * right, 0) << "base " << base << ", left " << left << ", right " << right;

    TempDir tmp("stratadem-lammps");
    LammpsScene scene;
    scene.width = width;
    scene.top = 2 * top;
    scene.dt = dt;
    scene.kn = kKn;
    scene.damping = 0;
    Engine engine(params(0.0), start, rules, 1, box(width, 3 * height), {});
    engine.set_time_step(dt);
    scene.gy = engine.params().gy;
    scene.skin = engine.params().skin;
    write_lammps_data(tmp / "pack", start, scene);
    write_lammps_settings(tmp / "pack.in", tmp / "pack", start, scene);
    constexpr long kSteps = 200;
    const std::string cmd = testing::shell_quote(lmp) + " -in " +
                            testing::shell_quote(testing::source_path("bench/lammps/in.pack")) + " -var scene " +
                            testing::shell_quote(tmp / "pack.in") + " -var steps " + std::to_string(kSteps) +
                            " -var dump " + testing::shell_quote(tmp / "final.dump") + " -log " +
                            testing::shell_quote(tmp / "log.lammps") + " -screen none";
    const int status = std::system(cmd.c_str());
    ASSERT_EQ(status, 0) << cmd << "\n" << testing::read_text_file(tmp / "log.lammps");

    engine.run(kSteps);
    const auto ours = testing::by_id(engine);
    const std::vector<DumpAtom> theirs = read_dump(tmp / "final.dump");
    ASSERT_EQ(static_cast<int>(theirs.size()), start.n) << testing::read_text_file(tmp / "log.lammps");
    double max_dx = 0, max_moved = 0, ke_theirs = 0;
    for (const DumpAtom& a : theirs) {
        const std::size_t k = static_cast<std::size_t>(a.id - 1);
        ASSERT_LT(k, ours.x.size()) << "LAMMPS atom id " << a.id;
        // the data file's densities give LAMMPS exactly stratadem's 2D masses
        ASSERT_EQ(a.mass, ours.m[k]) << "mass of id " << k;
        max_dx = std::max({max_dx, std::fabs(a.x - ours.x[k]), std::fabs(a.y - ours.y[k])});
        max_moved = std::max(max_moved, std::hypot(ours.x[k] - s.x[k], ours.y[k] - s.y[k]));
        ke_theirs += 0.5 * a.mass * (a.vx * a.vx + a.vy * a.vy);
    }
    const double ke_ours = kinetic_energy(engine.state());
    EXPECT_GT(max_moved, 1e-3) << "nothing moved: the comparison would be empty";
    EXPECT_LT(max_dx, 1e-6) << "largest position difference to LAMMPS after " << kSteps << " steps, m";
    EXPECT_GT(ke_ours, 0.0);
    EXPECT_LT(std::fabs(ke_ours - ke_theirs), 1e-8 * ke_ours)
        << "kinetic energy " << ke_ours << " J, LAMMPS " << ke_theirs << " J";
    std::printf("LAMMPS side by side: %d discs, %d contacts, %ld steps: largest position difference %.3g m, "
                "kinetic energy %.10g J (relative difference to LAMMPS %.3g), largest displacement %.3g m\n",
                start.n, contacts, kSteps, max_dx, ke_ours, std::fabs(ke_ours - ke_theirs) / ke_ours, max_moved);
}

}  // namespace
}  // namespace stratadem
