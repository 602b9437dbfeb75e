#pragma once
//! \file types.hpp  Execution/memory spaces and View aliases shared by every kernel.
#include <Kokkos_Core.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

namespace stratadem {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using RangePolicy = Kokkos::RangePolicy<ExecSpace>;

template <class T> using View1 = Kokkos::View<T*, MemSpace>;
//! Per-particle 2D vectors (x, y components side by side).
using VecView = Kokkos::View<double* [2], Kokkos::LayoutRight, MemSpace>;

//! The first n entries of buffer, which is reallocated first (contents lost, room for n + n/8) when
//! it holds fewer: persistent work arrays that are not reallocated at every use.
template <class V> V leading(V& buffer, int n, const char* label)
{
    if (static_cast<int>(buffer.extent(0)) < n) buffer = V(std::string(label), n + n / 8);
    if constexpr (V::rank == 1)
        return Kokkos::subview(buffer, std::make_pair(0, n));
    else
        return Kokkos::subview(buffer, std::make_pair(0, n), Kokkos::ALL);
}

//! Square root usable in kernels on every backend (Kokkos::sqrt is not in Kokkos 3.4; the global
//! ::sqrt is a device function under CUDA and HIP).
KOKKOS_INLINE_FUNCTION double dem_sqrt(double v)
{
    return ::sqrt(v);
}

}  // namespace stratadem
