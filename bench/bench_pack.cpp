//! \file bench_pack.cpp  Building, settling and caching the benchmark pack.
#include "bench/bench_pack.hpp"

#include "core/io/atomic_file.hpp"
#include "core/geometry/random.hpp"
#include "experiments/runtime/child_process.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/particles.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <utility>

namespace stratadem::bench {
namespace {

// Bump when the recipe or the file layout changes: old caches are then rebuilt, never misread.
constexpr std::uint32_t kFormat = 4;
constexpr char kMagic[8] = {'S', 'D', 'B', 'P', 'A', 'C', 'K', '\0'};
constexpr int kTileDiscs = 50000;  // the settled pack larger packs are tiled from

struct Header {
    char magic[8];
    std::uint32_t format;
    std::uint32_t pad;
    std::int64_t n;
    std::uint64_t seed;
    double width, height, wall_height, max_speed;
    std::int64_t settle_steps;
};

std::string cache_file(const std::string& dir, int n, std::uint64_t seed)
{
    return (std::filesystem::path(dir) / ("bench_pack_" + std::to_string(n) + "_" + std::to_string(seed) + ".bin"))
        .string();
}

bool read_cache(const std::string& path, int n, std::uint64_t seed, SettledPack& pack)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    Header h{};
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0 || h.format != kFormat || h.n != n || h.seed != seed)
        return false;
    pack.discs.resize(static_cast<std::size_t>(n));
    if (!in.read(reinterpret_cast<char*>(pack.discs.data()), static_cast<std::streamsize>(sizeof(Disc) * n)))
        return false;
    pack.n = n;
    pack.seed = seed;
    pack.width = h.width;
    pack.height = h.height;
    pack.wall_height = h.wall_height;
    pack.max_speed = h.max_speed;
    pack.settle_steps = h.settle_steps;
    pack.from_cache = true;
    return true;
}

void write_cache(const std::string& path, const SettledPack& pack)
{
    Header h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.format = kFormat;
    h.n = pack.n;
    h.seed = pack.seed;
    h.width = pack.width;
    h.height = pack.height;
    h.wall_height = pack.wall_height;
    h.max_speed = pack.max_speed;
    h.settle_steps = pack.settle_steps;
    std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
    bytes.append(reinterpret_cast<const char*>(pack.discs.data()), sizeof(Disc) * pack.discs.size());
    write_file_atomically(path, bytes);
}

//! Mean disc area of the radius distribution of draw_radius (equal-probability classes).
double mean_disc_area(const PackRecipe& r)
{
    double s = 0;
    for (int k = 0; k < r.classes; ++k) {
        const double rad = r.rmin + (r.rmax - r.rmin) * k / (r.classes - 1);
        s += rad * rad;
    }
    return M_PI * s / r.classes;
}

std::unique_ptr<Engine> repulsion_engine(const SettledPack& pack, const HostState& particles, const PackRecipe& rc,
                                         double damping)
{
    PairRule rule;
    rule.kn = rc.kn;
    auto e = std::make_unique<Engine>(bench_params(damping), particles, std::vector<PairRule>{rule}, 1,
                                      box_walls(pack, rc.kn), std::vector<Body>{});
    e->set_time_step(rc.dt_factor * e->critical_step(6).dt);
    return e;
}

//! The loose start of a pack: n discs dropped into a box of width aspect x the settled height.
std::vector<Disc> loose_start(SettledPack& pack, const PackRecipe& rc)
{
    const double h = std::sqrt(pack.n * mean_disc_area(rc) / (rc.fill * rc.aspect));
    pack.width = rc.aspect * h;
    Random rng(pack.seed);
    // loose_pack stops at an area, not a count: ask for 5% more and keep the first n (the lowest rows)
    std::vector<Disc> discs = loose_pack(0.0, 0.0, pack.width, 1.05 * h, rc.rmin, rc.rmax, rc.classes, rc.fill, rng);
    if (static_cast<int>(discs.size()) < pack.n) throw std::runtime_error("bench pack: loose_pack gave too few discs");
    discs.resize(static_cast<std::size_t>(pack.n));
    return discs;
}

//! A pack too large to settle from a loose fall in reasonable time: `copies` of the settled pack `tile`
//! side by side, each in its own box (box_walls gives every tile its two side walls), so it is settled as
//! it stands. The boxes are one r_max apart: the discs pressed into a side wall (by about 0.2 m at the
//! base of a 3 km pack) must not press into those of the next box as well.
void tile_pack(SettledPack& pack, const SettledPack& tile, int copies)
{
    pack.discs.clear();
    pack.discs.reserve(static_cast<std::size_t>(pack.n));
    pack.tile_width = tile.width;
    pack.tile_pitch = tile.width + PackRecipe{}.rmax;
    for (int c = 0; c < copies; ++c)
        for (Disc d : tile.discs) {
            d.x += c * pack.tile_pitch;
            pack.discs.push_back(d);
        }
    pack.tiles = copies;
    pack.width = (copies - 1) * pack.tile_pitch + tile.width;
    pack.height = tile.height;
    pack.wall_height = tile.wall_height;
    pack.max_speed = tile.max_speed;
}

void settle(SettledPack& pack, std::vector<Disc> discs, const PackRecipe& rc)
{
    const auto t0 = std::chrono::steady_clock::now();
    double top = 0;
    for (const auto& d : discs) top = std::max(top, d.y + d.r);
    pack.wall_height = 1.1 * top;

    HostState particles = make_particles(discs, {rc.density});
    // phase 1: fall with light drag; phase 2: heavier drag stops the bouncing. The drag only acts
    // while settling; the benchmarks themselves run with their own damping.
    auto engine = repulsion_engine(pack, particles, rc, rc.fall_damping);
    std::fprintf(stderr, "# settling %d discs in a %.0f m wide box (dt = %.3g s) ...\n", pack.n, pack.width,
                 engine->params().dt);
    constexpr long chunk = 500;
    bool quenching = false;
    double ke_peak = 0;
    long steps = 0, quench_start = 0;
    double mass = 0;
    for (int i = 0; i < particles.n; ++i) mass += particles.mass(i);
    FastestParticle fast;
    while (steps < rc.max_steps) {
        engine->run(chunk);
        steps += chunk;
        fast = fastest_particle(engine->state());
        const double ke = kinetic_energy(engine->state());
        ke_peak = std::max(ke_peak, ke);
        if (steps % 2000 == 0 || quenching)
            std::fprintf(stderr, "#   step %6ld  max speed %8.3f m/s  rms speed %8.4f m/s%s\n", steps, fast.speed,
                         std::sqrt(2 * ke / mass), quenching ? "  (quench)" : "");
        if (quenching && steps - quench_start >= rc.min_quench_steps && fast.speed < rc.settled_speed) break;
        if (!quenching && ke < 0.02 * ke_peak) {
            particles = to_host(engine->state());
            engine = repulsion_engine(pack, particles, rc, rc.quench_damping);
            quenching = true;
            quench_start = steps;
        }
    }
    const HostState settled = to_host(engine->state());
    pack.discs = discs_of(settled);
    pack.height = 0;
    for (const auto& d : pack.discs) pack.height = std::max(pack.height, d.y + d.r);
    pack.settle_steps = steps;
    pack.max_speed = fast.speed;
    pack.settle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "# settled %d discs in %ld steps (%.1f s): %.0f m wide, %.0f m high, max speed %.3g m/s\n",
                 pack.n, steps, pack.settle_seconds, pack.width, pack.height, pack.max_speed);
}

}  // namespace

std::string default_cache_dir()
{
    if (const char* env = std::getenv("STRATADEM_BENCH_CACHE"); env && *env) return env;
    try {
        const std::filesystem::path exe = current_executable();
        if (exe.has_parent_path()) return exe.parent_path().string();
    } catch (const std::exception&) {  // no /proc/self/exe: the working directory
    }
    return ".";
}

EngineParams bench_params(double damping)
{
    EngineParams p;
    p.gx = 0.0;
    p.gy = PackRecipe{}.gy;
    p.damping = damping;
    return p;
}

std::vector<WallSegment> box_walls(const SettledPack& pack, double kn)
{
    const double w = pack.width, h = pack.wall_height;
    if (pack.tiles <= 1)
        return {WallSegment{0, 0, w, 0, kn, -1}, WallSegment{0, 0, 0, h, kn, -1}, WallSegment{w, 0, w, h, kn, -1}};
    std::vector<WallSegment> walls{WallSegment{0, 0, w, 0, kn, -1}};
    for (int c = 0; c < pack.tiles; ++c)  // each tile's two sides
        for (double x : {c * pack.tile_pitch, c * pack.tile_pitch + pack.tile_width})
            walls.push_back(WallSegment{x, 0, x, h, kn, -1});
    return walls;
}

HostState pack_particles(const SettledPack& pack, const PackRecipe& recipe)
{
    return make_particles(pack.discs, {recipe.density});
}

const SettledPack& settled_pack(int n, std::uint64_t seed, const std::string& cache_dir)
{
    static std::map<std::pair<int, std::uint64_t>, SettledPack> packs;
    const auto key = std::make_pair(n, seed);
    if (auto it = packs.find(key); it != packs.end()) return it->second;
    SettledPack pack;
    pack.n = n;
    pack.seed = seed;
    pack.cache_path = cache_file(cache_dir, n, seed);
    if (read_cache(pack.cache_path, n, seed, pack)) {
        std::fprintf(stderr, "# pack of %d discs (seed %llu) read from %s\n", n, static_cast<unsigned long long>(seed),
                     pack.cache_path.c_str());
    } else if (n > 100000 && n % kTileDiscs == 0) {  // 1M: 20 boxes of the settled 50k pack, not cached
        tile_pack(pack, settled_pack(kTileDiscs, seed, cache_dir), n / kTileDiscs);
        std::fprintf(stderr, "# pack of %d discs: %d copies of the settled %d-disc pack in boxes side by side\n", n,
                     pack.tiles, kTileDiscs);
        return packs.emplace(key, std::move(pack)).first->second;
    } else {
        const PackRecipe rc;
        settle(pack, loose_start(pack, rc), rc);
        try {
            write_cache(pack.cache_path, pack);
            std::fprintf(stderr, "# pack cached in %s\n", pack.cache_path.c_str());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "# warning: could not cache the pack: %s\n", e.what());
        }
    }
    return packs.emplace(key, std::move(pack)).first->second;
}

int touching_pairs(const Engine& engine)
{
    const auto& s = engine.state();
    const auto& nl = engine.neighbours();
    const auto x = s.x;
    const auto rad = s.radius;
    const auto pi = nl.pair_i, pj = nl.pair_j;
    int count = 0;
    Kokkos::parallel_reduce(
        "bench::touching", RangePolicy(0, nl.npairs),
        KOKKOS_LAMBDA(int p, int& c) {
            const int i = pi(p), j = pj(p);
            const double dx = x(j, 0) - x(i, 0), dy = x(j, 1) - x(i, 1);
            const double R = rad(i) + rad(j);
            if (dx * dx + dy * dy < R * R) ++c;
        },
        count);
    return count;
}

int intact_listed_bonds(const Engine& engine)
{
    if (!engine.bonded()) return 0;
    const auto pb = engine.pair_bond();
    const auto broken = engine.bonds().broken;
    int count = 0;
    Kokkos::parallel_reduce(
        "bench::intact_bonds", RangePolicy(0, engine.neighbours().npairs),
        KOKKOS_LAMBDA(int p, int& c) {
            if (pb(p) >= 0 && !broken(pb(p))) ++c;
        },
        count);
    return count;
}

}  // namespace stratadem::bench
