//! \file bench_lammps.cpp  The LAMMPS data export and the whole-run mode of the bench (bench_lammps.hpp).
#include "bench/bench_lammps.hpp"

#include "bench/bench_models.hpp"
#include "kernels/bonds.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/lammps_export.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace stratadem::bench {

void write_lammps_case(const std::string& case_and_path)
{
    const auto colon = case_and_path.find(':');
    if (colon == std::string::npos || colon + 1 == case_and_path.size())
        throw std::invalid_argument("--stratadem_lammps_data=" + case_and_path +
                                    ": expected <model>/<N>:PATH, e.g. frictional/50000:/tmp/pack");
    const Case c = parse_case(case_and_path.substr(0, colon));
    const std::string path =
        std::filesystem::absolute(case_and_path.substr(colon + 1)).string();  // read_data from any directory
    const SettledPack& pack = settled_pack(c.n, kSeed, default_cache_dir());
    const auto engine = make_engine(c.model, pack);
    const PairRule rule = rule_of(c.model);
    const PackRecipe rc;
    LammpsScene scene;
    scene.width = pack.width;
    scene.top = pack.wall_height;
    scene.dt = engine->params().dt;
    scene.kn = rule.kn;
    scene.ks = rule.ks;
    scene.mu = rule.mu;
    scene.gy = engine->params().gy;
    scene.damping = engine->params().damping;
    scene.skin = engine->params().skin;
    const HostState particles = pack_particles(pack, rc);
    // the engine's intact bonds: those stretched past (1 + eps_b) R broke when bonding computed the forces,
    // as stratadem's first step would see them; LAMMPS's bonds never break
    scene.bonds = intact_bond_ids(engine->bonds());
    write_lammps_data(path, particles, scene);
    write_lammps_settings(path + ".in", path, particles, scene);
    std::printf("wrote %s (%d discs, %zu bonds) and %s (model %s, dt %.6g s)\n", path.c_str(), particles.n,
                scene.bonds.size(), (path + ".in").c_str(), model_name(c.model), scene.dt);
}

void run_case(const std::string& case_name, long steps)
{
    if (steps <= 0) throw std::invalid_argument("--steps must be a positive number of steps");
    const Case c = parse_case(case_name);
    auto engine = make_engine(c.model, settled_pack(c.n, kSeed, default_cache_dir()));
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    engine->run(steps);
    Kokkos::fence();
    const double loop = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const HostState h = to_host(engine->state());
    double xsum = 0, ysum = 0;
    for (int i = 0; i < h.n; ++i) {
        xsum += h.x(i, 0);
        ysum += h.x(i, 1);
    }
    std::printf("stratadem_run case=%s steps=%ld loop_s=%.6f ke=%.15g xsum=%.15g ysum=%.15g bonds_intact=%d\n",
                c.name().c_str(), steps, loop, kinetic_energy(engine->state()), xsum, ysum,
                engine->bonded() ? engine->bonds().count - count_broken(engine->bonds()) : 0);
    std::fflush(stdout);
}

}  // namespace stratadem::bench
