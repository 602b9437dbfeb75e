#pragma once
//! \file state.hpp  The particle state: a structure of arrays of Kokkos Views, in double precision.
#include "kernels/types.hpp"

#include <string>
#include <type_traits>

namespace stratadem {

//! All per-particle arrays. Index i is the particle's current slot (it changes when particles are
//! reordered by cell); `id` is its permanent identity. Units: m, m/s, N, kg.
struct State {
    int n = 0;               //!< number of particles
    VecView x;               //!< centre position, m
    VecView v;               //!< velocity, m/s
    VecView f;               //!< total force of the last evaluation, N (per metre of thickness)
    View1<double> radius;    //!< m
    View1<double> mass;      //!< kg (density * pi * r^2 * 1 m)
    View1<double> inv_mass;  //!< 1/kg
    View1<int> material;     //!< material index into the scene's table
    View1<int> layer;        //!< stratigraphic layer id (bonds may be restricted to one layer)
    View1<int> package;      //!< 0 pregrowth, 1 early growth, 2 late growth (colouring, analysis)
    View1<int> body;         //!< -1: free; else index of the rigid body that drives it (kinematic)
    View1<std::int64_t> id;  //!< permanent particle id, 0..n-1 at creation, growth continues the count

    //! Allocate (or grow, keeping the first min(n, old n) entries) every array to n particles.
    void resize(int new_n);
};

//! Host copy of a State's arrays (for building, I/O and tests).
struct HostState {
    int n = 0;
    VecView::host_mirror_type x, v, f;
    View1<double>::host_mirror_type radius, mass, inv_mass;
    View1<int>::host_mirror_type material, layer, package, body;
    View1<std::int64_t>::host_mirror_type id;
};

//! Apply fn(array, label) to every per-particle array of a State or HostState, in a fixed order.
template <class S, class Fn> void for_each_array(S& s, Fn&& fn)
{
    fn(s.x, "dem::x");
    fn(s.v, "dem::v");
    fn(s.f, "dem::f");
    fn(s.radius, "dem::radius");
    fn(s.mass, "dem::mass");
    fn(s.inv_mass, "dem::inv_mass");
    fn(s.material, "dem::material");
    fn(s.layer, "dem::layer");
    fn(s.package, "dem::package");
    fn(s.body, "dem::body");
    fn(s.id, "dem::id");
}

//! Apply fn(a_array, b_array) to matching arrays of two states (device/host), in the same order.
template <class A, class B, class Fn> void for_each_array_pair(A& a, B& b, Fn&& fn)
{
    fn(a.x, b.x);
    fn(a.v, b.v);
    fn(a.f, b.f);
    fn(a.radius, b.radius);
    fn(a.mass, b.mass);
    fn(a.inv_mass, b.inv_mass);
    fn(a.material, b.material);
    fn(a.layer, b.layer);
    fn(a.package, b.package);
    fn(a.body, b.body);
    fn(a.id, b.id);
}

HostState to_host(const State& s);
void from_host(const HostState& h, State& s);

}  // namespace stratadem
