#pragma once
//! \file diagnostics.hpp  Reductions over particles in a fixed order (bit-identical at any thread
//! count): energies, speeds, reactions, and the checks of the stability guard.
#include "kernels/contact_law.hpp"
#include "kernels/state.hpp"

#include <string>

namespace stratadem {

namespace detail {
//! Block sums of deterministic_sum, kept between calls and grown when too small (host code calls
//! it from one thread at a time). Released by a Kokkos finalize hook.
View1<double> sum_blocks(int nblocks);
}  // namespace detail

//! Sum of value(i) for 0 <= i < n in a fixed order: fixed blocks of 256 summed sequentially,
//! then the block sums added in order by one thread. Independent of the thread count.
template <class Fn> double deterministic_sum(const char* label, int n, Fn value)
{
    constexpr int block = 256;
    const int nblocks = (n + block - 1) / block;
    const View1<double> partial = detail::sum_blocks(nblocks);
    Kokkos::parallel_for(
        label, RangePolicy(0, nblocks), KOKKOS_LAMBDA(int b) {
            double s = 0.0;
            const int end = (b + 1) * block < n ? (b + 1) * block : n;
            for (int i = b * block; i < end; ++i) s += value(i);
            partial(b) = s;
        });
    double total = 0.0;
    // one iteration: the block sums are added in order, on the device, with no host copy
    Kokkos::parallel_reduce(
        label, RangePolicy(0, 1),
        KOKKOS_LAMBDA(int, double& t) {
            for (int b = 0; b < nblocks; ++b) t += partial(b);
        },
        total);
    return total;
}

//! Value and slot for MaxLowestSlot.
struct ValueSlot {
    double val;
    int loc;
};

//! Max-with-location reducer whose join also compares the slot: of equal values the lowest slot
//! wins, whatever order the partial results are joined in (Kokkos::MaxLoc keeps either).
struct MaxLowestSlot {
    using reducer = MaxLowestSlot;
    using value_type = ValueSlot;
    using result_view_type = Kokkos::View<value_type, Kokkos::HostSpace>;

    KOKKOS_INLINE_FUNCTION explicit MaxLowestSlot(value_type& result) : result_(&result), scalar_(true) {}
    KOKKOS_INLINE_FUNCTION explicit MaxLowestSlot(const result_view_type& result) : result_(result), scalar_(false) {}

    KOKKOS_INLINE_FUNCTION static bool better(double v, int l, double bv, int bl)
    {
        return v > bv || (v == bv && l < bl);
    }
    KOKKOS_INLINE_FUNCTION void join(value_type& dest, const value_type& src) const
    {
        if (better(src.val, src.loc, dest.val, dest.loc)) dest = src;
    }
#if KOKKOS_VERSION < 40000
    // Kokkos 3.x joins through volatile references on some paths; 4.x no longer does
    KOKKOS_INLINE_FUNCTION void join(volatile value_type& dest, const volatile value_type& src) const
    {
        if (better(src.val, src.loc, dest.val, dest.loc)) {
            dest.val = src.val;
            dest.loc = src.loc;
        }
    }
#endif
    KOKKOS_INLINE_FUNCTION void init(value_type& v) const
    {
        v.val = Kokkos::reduction_identity<double>::max();
        v.loc = Kokkos::reduction_identity<int>::min();  // INT_MAX: loses every tie
    }
    KOKKOS_INLINE_FUNCTION value_type& reference() const
    {
        return *result_.data();
    }
    KOKKOS_INLINE_FUNCTION result_view_type view() const
    {
        return result_;
    }
    KOKKOS_INLINE_FUNCTION bool references_scalar() const
    {
        return scalar_;
    }

private:
    result_view_type result_;
    bool scalar_;
};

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

//! Free particles (body < 0).
int count_free(const State& s);

//! Free particles at least this fast, m/s.
int count_faster(const State& s, double speed);

//! One more than the largest particle id.
std::int64_t id_limit(const State& s);

//! Sum of the heights y (m) of the particles whose permanent id maps to `group` in `group_of_id`
//! (indexed by id; an id past its end belongs to no group). Fixed-order sum.
double group_height_sum(const State& s, const View1<int>& group_of_id, int group);

}  // namespace stratadem
