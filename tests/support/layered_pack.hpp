#pragma once
// A layered hexagonal pack of touching discs as a snapshot Frame: the synthetic section of the analysis tests.
#include "core/io/snapshot_io.hpp"

#include <cmath>
#include <cstdint>

namespace stratadem::testing {

//! Hex-packed discs of radius r over [0, width] x [0, height], layer = floor(y / layer_h), package 0, free.
inline Frame layered_pack(double width = 6000.0, double height = 1000.0, double r = 10.0, double layer_h = 100.0)
{
    Frame f;
    const double dy = std::sqrt(3.0) * r;
    std::int64_t id = 0;
    int row = 0;
    for (double y = r; y < height - r + 1e-9; y += dy, ++row)
        for (double x = (row % 2 ? 2 * r : r); x < width - r + 1e-9; x += 2 * r) {
            f.x.push_back(x);
            f.y.push_back(y);
            f.radius.push_back(r);
            f.layer.push_back(static_cast<int>(std::floor(y / layer_h)));
            f.package.push_back(0);
            f.body.push_back(-1);
            f.material.push_back(0);
            f.id.push_back(id++);
        }
    f.vx.assign(f.x.size(), 0.0);
    f.vy.assign(f.x.size(), 0.0);
    f.material_names = {"cover"};
    return f;
}

//! `f` with the block right of a plane through (x_top, y_top) that dips `dip_deg` towards +x moved `d` down
//! the plane: a synthetic normal fault cutting the pack.
inline Frame slid_down_plane(const Frame& f, double x_top, double y_top, double dip_deg, double d)
{
    const double dip = dip_deg * 3.14159265358979323846 / 180.0;
    Frame g = f;
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.x[i] > x_top + (y_top - f.y[i]) / std::tan(dip)) g.x[i] += d * std::cos(dip), g.y[i] -= d * std::sin(dip);
    return g;
}

}  // namespace stratadem::testing
