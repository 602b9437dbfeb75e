// Side by side with LAMMPS (docs/performance.md): a small settled pack, frictionless Hooke normal springs (and,
// in the second test, elastic bonds), no damping, gravity and the bench's three walls, 200 steps in stratadem
// (Engine) and in LAMMPS (`lmp` on the data file of kernels/lammps_export.hpp, with the bench's own input
// bench/lammps/in.pack). With the same physics both give the same trajectories up to rounding (about 1e-8 m
// here). Skipped when `lmp` is not on PATH (Debian's lammps package; .ci/run installs it).
#include "../support/engine_fixtures.hpp"
#include "../support/physics_helpers.hpp"
#include "../support/scene_helpers.hpp"

#include "core/geometry/packing.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/bonds.hpp"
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

//! A ~900-disc pack of the bench's radii in a box 2.5 times wider than high, settled with drag, checked to
//! press on itself and on all three walls (the comparison is only worth something then).
struct SettledBox {
    double width = 1000, height = 400, top = 0;
    HostState start;
};

SettledBox settled_box()
{
    SettledBox b;
    Random rng(7);
    const std::vector<Disc> discs = loose_pack(0, 0, b.width, b.height, kRmin, kRmax, 4, 0.8, rng);
    Engine settle(params(0.5), make_particles(discs, {kDensity}), testing::one_rule(kKn), 1, box(b.width, 3 * b.height),
                  {});
    settle.set_time_step(0.35 * settle.critical_step(6).dt);
    settle.run(10000);
    b.start = to_host(settle.state());
    for (int i = 0; i < b.start.n; ++i) b.top = std::max(b.top, b.start.x(i, 1) + b.start.radius(i));
    const auto s = testing::by_id(b.start);
    int contacts = 0, base = 0, left = 0, right = 0;
    for (int i = 0; i < b.start.n; ++i) {
        for (int j = i + 1; j < b.start.n; ++j)
            contacts += std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) < s.r[i] + s.r[j];
        base += s.y[i] < s.r[i];
        left += s.x[i] < s.r[i];
        right += s.x[i] > b.width - s.r[i];
    }
    EXPECT_GT(b.start.n, 500);
    EXPECT_GT(contacts, b.start.n) << "the pack is not dense";
    EXPECT_GT(base * left * right, 0) << "base " << base << ", left " << left << ", right " << right;
    return b;
}

//! The scene of `engine` (its dt, skin and gravity, no drag) for the exporter, with the box's walls.
LammpsScene scene_of(const Engine& engine, const SettledBox& b)
{
    LammpsScene scene;
    scene.width = b.width;
    scene.top = 2 * b.top;
    scene.dt = engine.params().dt;
    scene.kn = kKn;
    scene.damping = 0;
    scene.gy = engine.params().gy;
    scene.skin = engine.params().skin;
    return scene;
}

//! Runs `engine` and LAMMPS (bench/lammps/in.pack on the exported scene) for `steps` steps from b.start and
//! asserts that every disc ends within 1e-6 m of LAMMPS's and the kinetic energies agree within 1e-8.
void expect_same_trajectories(const std::string& lmp, Engine& engine, const SettledBox& b, const LammpsScene& scene,
                              long steps, const char* what)
{
    TempDir tmp("stratadem-lammps");
    write_lammps_data(tmp / "pack", b.start, scene);
    write_lammps_settings(tmp / "pack.in", tmp / "pack", b.start, scene);
    const std::string cmd = testing::shell_quote(lmp) + " -in " +
                            testing::shell_quote(testing::source_path("bench/lammps/in.pack")) + " -var scene " +
                            testing::shell_quote(tmp / "pack.in") + " -var steps " + std::to_string(steps) +
                            " -var dump " + testing::shell_quote(tmp / "final.dump") + " -log " +
                            testing::shell_quote(tmp / "log.lammps") + " -screen none";
    const int status = std::system(cmd.c_str());
    ASSERT_EQ(status, 0) << cmd << "\n" << testing::read_text_file(tmp / "log.lammps");

    engine.run(steps);
    const auto s = testing::by_id(b.start);
    const auto ours = testing::by_id(engine);
    const std::vector<DumpAtom> theirs = read_dump(tmp / "final.dump");
    ASSERT_EQ(static_cast<int>(theirs.size()), b.start.n) << testing::read_text_file(tmp / "log.lammps");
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
    EXPECT_LT(max_dx, 1e-6) << "largest position difference to LAMMPS after " << steps << " steps, m";
    EXPECT_GT(ke_ours, 0.0);
    EXPECT_LT(std::fabs(ke_ours - ke_theirs), 1e-8 * ke_ours)
        << "kinetic energy " << ke_ours << " J, LAMMPS " << ke_theirs << " J";
    std::printf("LAMMPS side by side (%s): %d discs, %ld steps: largest position difference %.3g m, "
                "kinetic energy %.10g J (relative difference to LAMMPS %.3g), largest displacement %.3g m\n",
                what, b.start.n, steps, max_dx, ke_ours, std::fabs(ke_ours - ke_theirs) / ke_ours, max_moved);
}

constexpr const char* kNoLammps = "lmp (LAMMPS) is not on PATH: install Debian's lammps package (apt-get install "
                                  "lammps; .ci/run does) to compare with LAMMPS";
constexpr long kSteps = 200;

TEST(LammpsSideBySide, FrictionlessPackAgreesWithLammpsFor200Steps)
{
    const std::string lmp = on_path("lmp");
    if (lmp.empty()) GTEST_SKIP() << kNoLammps;
    const SettledBox b = settled_box();
    ASSERT_FALSE(HasFailure());
    Engine engine(params(0.0), b.start, testing::one_rule(kKn), 1, box(b.width, 3 * b.height), {});
    engine.set_time_step(0.35 * engine.critical_step(6).dt);
    expect_same_trajectories(lmp, engine, b, scene_of(engine, b), kSteps, "frictionless");
}

// Bonds made across gaps below 0.5 m pull their discs together: LAMMPS's tension-only table bond plus its
// contact must give stratadem's kn (R - r) at every r. eps_b = 0.4 keeps every bond intact for the run
// (LAMMPS's do not break) and inside the tables' 3R/2.
TEST(LammpsSideBySide, BondedPackAgreesWithLammpsFor200Steps)
{
    const std::string lmp = on_path("lmp");
    if (lmp.empty()) GTEST_SKIP() << kNoLammps;
    const SettledBox b = settled_box();
    ASSERT_FALSE(HasFailure());
    Engine engine(params(0.0), b.start, testing::one_rule(kKn, 0, 0, 0, 0.4, 1), 1, box(b.width, 3 * b.height), {});
    const int nbonds = engine.create_bonds(0.5);
    engine.set_time_step(0.35 * engine.critical_step(6).dt);  // bonds count in Z
    ASSERT_GT(nbonds, b.start.n) << "too few bonds for the comparison to test them";
    LammpsScene scene = scene_of(engine, b);
    scene.bonds = intact_bond_ids(engine.bonds());
    // bonds in tension are what the table adds: some must start stretched
    const auto s = testing::by_id(b.start);
    int stretched = 0;
    for (const auto& [i, j] : scene.bonds) {
        const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
        stretched += std::hypot(s.x[uj] - s.x[ui], s.y[uj] - s.y[ui]) > s.r[ui] + s.r[uj];
    }
    ASSERT_GT(stretched, 50) << "of " << nbonds << " bonds";
    expect_same_trajectories(lmp, engine, b, scene, kSteps, "bonded");
    EXPECT_EQ(count_broken(engine.bonds()), 0) << "a bond broke: LAMMPS's do not, so the runs differ";
}

}  // namespace
}  // namespace stratadem
