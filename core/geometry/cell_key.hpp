#pragma once
//! \file cell_key.hpp  The hash-map key of a 2D grid cell (host code: deposition, horizons, strain).
#include <cstdint>

namespace stratadem {

//! Cell (a, b) as one integer: a in the high 32 bits, b in the low 32 (two's complement), shifted as
//! unsigned (a left shift of a negative signed value is undefined in C++17).
inline long long cell_key(long long a, long long b)
{
    return static_cast<long long>((static_cast<unsigned long long>(a) << 32) ^
                                  (static_cast<unsigned long long>(b) & 0xffffffffULL));
}

}  // namespace stratadem
