#pragma once
//! \file vec2.hpp  A plain 2D vector for host-side geometry (kernels use scalar components).
#include <cmath>

namespace stratadem {

//! 2D vector in metres (or m/s, N, ... as the name of the variable says).
struct Vec2 {
    double x = 0.0;
    double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b)
{
    return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b)
{
    return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(double s, Vec2 a)
{
    return {s * a.x, s * a.y};
}
inline double dot(Vec2 a, Vec2 b)
{
    return a.x * b.x + a.y * b.y;
}
inline double norm(Vec2 a)
{
    return std::sqrt(dot(a, a));
}

}  // namespace stratadem
