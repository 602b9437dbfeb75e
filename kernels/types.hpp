#pragma once
//! \file types.hpp  Execution/memory spaces and View aliases shared by every kernel.
#include <Kokkos_Core.hpp>

#include <cmath>
#include <cstdint>

namespace stratadem {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using RangePolicy = Kokkos::RangePolicy<ExecSpace>;

template <class T>
using View1 = Kokkos::View<T*, MemSpace>;
//! Per-particle 2D vectors (x, y components side by side).
using VecView = Kokkos::View<double* [2], Kokkos::LayoutRight, MemSpace>;

//! Square root usable in kernels on every backend (Kokkos::sqrt is not in Kokkos 3.4; the global
//! ::sqrt is a device function under CUDA and HIP).
KOKKOS_INLINE_FUNCTION double dem_sqrt(double v) { return ::sqrt(v); }

} // namespace stratadem
