#pragma once
//! \file diagnostics.hpp  Reductions over particles in a fixed order (bit-identical at any thread
//! count): energies, speeds, reactions, and the checks of the stability guard.
#include "kernels/contact_law.hpp"
#include "kernels/state.hpp"

#include <string>

namespace stratadem {

//! Sum of value(i) for 0 <= i < n in a fixed order: fixed blocks of 256 summed sequentially,
//! then the block sums added on the host in order. Independent of the thread count.
template <class Fn>
double deterministic_sum(const char* label, int n, Fn value)
{
    constexpr int block = 256;
    const int nblocks = (n + block - 1) / block;
    View1<double> partial(std::string(label), nblocks);
    Kokkos::parallel_for(
        label, RangePolicy(0, nblocks), KOKKOS_LAMBDA(int b) {
            double s = 0.0;
            const int end = (b + 1) * block < n ? (b + 1) * block : n;
            for (int i = b * block; i < end; ++i) s += value(i);
            partial(b) = s;
        });
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), partial);
    double total = 0.0;
    for (int b = 0; b < nblocks; ++b) total += h(b);
    return total;
}

//! Kinetic energy of the free particles, J (per metre of thickness).
double kinetic_energy(const State& s);

//! Largest speed of a free particle (m/s) and its slot.
struct FastestParticle {
    double speed = 0;
    int slot = -1;
};
FastestParticle fastest_particle(const State& s);

//! First slot whose position, velocity or force is NaN or infinite, or -1.
int first_non_finite(const State& s);

//! Total force on the kinematic particles of body b (what the body must supply), N.
void body_reaction(const State& s, int b, double& fx, double& fy);

//! Total force the particles exert on wall w (minus the force the wall exerts on them), N.
void wall_reaction(const State& s, const View1<WallSegment>& walls, int w, double& fx, double& fy);

} // namespace stratadem
