#pragma once
//! \file bench_pack.hpp  The settled, dense polydisperse pack the step benchmarks run on, built once per
//! (N, seed) and cached on disk (so a rerun does not settle 100k discs again).
//!
//! Recipe (docs/performance.md): radii 6.25-15.625 m in 4 classes, density 2500 kg/m^3, a box of width
//! W = 2.5 H where W H * 0.8 holds the disc area (loose_pack fill 0.8), three walls (base, two sides),
//! gravity -9.81 m/s^2, repulsion-only contacts kn = 2e9 N/m, dt = 0.35 * critical_step(6), settled
//! until the fastest disc is slower than
//! `settled_speed` (light drag while the pack falls, heavier drag once it has landed). A pack of more than
//! 100k discs (1M) is instead copies of the settled 50k pack, each in its own box, side by side, r_max apart.
#include "core/geometry/packing.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/engine.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace stratadem::bench {

//! Material and scene constants shared by every step benchmark.
struct PackRecipe {
    double rmin = 6.25, rmax = 15.625;  //!< m
    int classes = 4;
    double density = 2500;         //!< kg/m^3
    double fill = 0.8;             //!< loose_pack area fraction of the box once settled
    double aspect = 2.5;           //!< box width / settled height
    double kn = 2e9;               //!< N/m, contacts and walls
    double gy = -9.81;             //!< m/s^2
    double dt_factor = 0.35;       //!< dt = dt_factor * critical_step(6)
    double fall_damping = 0.25;    //!< 1/s while the pack falls
    double quench_damping = 2.0;   //!< 1/s once the fall is over (KE < 2% of its peak), to stop the bouncing
    long min_quench_steps = 2000;  //!< at least this many steps at quench_damping
    double settled_speed = 1.0;    //!< m/s: settled when the fastest disc is slower. A frictionless pack
                                   //!< keeps creeping (rattlers, local slips): the rms speed is then ~0.03 m/s
    long max_steps = 60000;        //!< give up settling after this many steps (the pack is used anyway)
};

//! A settled pack: discs in slot order (already sorted by cell), and the box.
struct SettledPack {
    int n = 0;
    std::uint64_t seed = 0;
    double width = 0;        //!< box [0, width] x [0, ...], m
    double height = 0;       //!< highest disc top after settling, m
    double wall_height = 0;  //!< height of the side walls, m
    int tiles = 1;           //!< boxes side by side (each a copy of one settled pack, with its own side walls)
    double tile_width = 0, tile_pitch = 0;  //!< m: a box's width and the distance from one box to the next
    std::vector<Disc> discs;
    long settle_steps = 0;  //!< steps it took (0 when loaded from the cache)
    double settle_seconds = 0;
    double max_speed = 0;  //!< fastest disc at the end of settling, m/s
    bool from_cache = false;
    std::string cache_path;
};

//! The pack for n discs and this seed: read from `cache_dir/bench_pack_<n>_<seed>.bin` when it is there
//! and matches the recipe, else built, settled and written there. Needs Kokkos initialised.
const SettledPack& settled_pack(int n, std::uint64_t seed, const std::string& cache_dir);

//! Where the cache goes: $STRATADEM_BENCH_CACHE if set, else the directory of the running executable
//! (inside the build tree), else the current directory.
std::string default_cache_dir();

//! The walls of the box (base, left, right; with tiles, each tile's left and right), all of stiffness kn.
std::vector<WallSegment> box_walls(const SettledPack& pack, double kn);

//! Engine parameters of the benchmark scenes: gravity, damping 0.5 1/s, dt unset.
EngineParams bench_params(double damping);

//! Host state of the pack (at rest), one material.
HostState pack_particles(const SettledPack& pack, const PackRecipe& recipe = {});

//! Listed pairs whose discs overlap (r < r_i + r_j) now.
int touching_pairs(const Engine& engine);

//! Intact bonds whose pair is listed now.
int intact_listed_bonds(const Engine& engine);

}  // namespace stratadem::bench
