#include "core/geometry/packing.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace stratadem {

double draw_radius(Random& rng, double rmin, double rmax, int classes)
{
    if (classes <= 1) return classes == 1 ? rmin : rng.uniform(rmin, rmax);
    const auto k = rng.below(static_cast<std::uint64_t>(classes));
    return rmin + (rmax - rmin) * static_cast<double>(k) / (classes - 1);
}

std::vector<double> radius_sizes(double rmin, double rmax, int classes)
{
    const int n = classes == 0 ? 8 : classes;
    std::vector<double> sizes;
    for (int k = 0; k < n; ++k) sizes.push_back(n == 1 ? rmin : rmin + (rmax - rmin) * k / (n - 1));
    return sizes;
}

RadiusDraw::RadiusDraw(double rmin, double rmax, int classes) : sizes_(radius_sizes(rmin, rmax, classes))
{
    double total = 0;
    for (double r : sizes_) cumulative_.push_back(total += 1.0 / r);
    for (double& c : cumulative_) c /= total;
}

std::size_t RadiusDraw::next(Random& rng) const
{
    const double u = rng.uniform();
    std::size_t k = 0;
    while (k + 1 < cumulative_.size() && u >= cumulative_[k]) ++k;
    return k;
}

double RadiusDraw::mean() const
{
    double m = 0, prev = 0;
    for (std::size_t k = 0; k < sizes_.size(); ++k) {
        m += (cumulative_[k] - prev) * sizes_[k];
        prev = cumulative_[k];
    }
    return m;
}

std::vector<Disc> loose_pack(double x0, double y0, double x1, double y1, double rmin, double rmax, int classes,
                             double fill, Random& rng)
{
    if (!(x1 > x0) || !(y1 > y0) || !(rmin > 0) || rmax < rmin || 2 * rmax > x1 - x0)
        throw std::invalid_argument("loose_pack: the box must be wider than the largest disc");
    const double target_area = fill * (x1 - x0) * (y1 - y0);
    const double row_height = 2.0 * rmax * 1.02;
    const double gap_max = 0.1 * rmin;
    std::vector<Disc> discs;
    double area = 0.0;
    double y = y0 + rmax * 1.01;
    while (area < target_area) {
        double x = x0;  // left edge of the next disc
        for (;;) {
            const double r = draw_radius(rng, rmin, rmax, classes);
            const double gap = rng.uniform(0.0, gap_max);
            if (x + gap + 2 * r > x1) break;
            // a small random vertical offset breaks the row symmetry
            const double dy = rng.uniform(-0.5, 0.5) * (rmax - r);
            discs.push_back({x + gap + r, y + dy, r});
            area += M_PI * r * r;
            x += gap + 2 * r;
            if (area >= target_area) break;
        }
        y += row_height;
    }
    return discs;
}

std::vector<Disc> hex_block(int rows, int cols, double r, double ox, double oy)
{
    std::vector<Disc> discs;
    discs.reserve(static_cast<std::size_t>(rows) * cols);
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i)
            discs.push_back({ox + 2.0 * r * i + (j % 2 ? r : 0.0), oy + std::sqrt(3.0) * r * j, r});
    return discs;
}

double area_fraction(const std::vector<Disc>& discs, double x0, double y0, double x1, double y1)
{
    double a = 0;
    for (const auto& d : discs)
        if (d.x >= x0 && d.x <= x1 && d.y >= y0 && d.y <= y1) a += M_PI * d.r * d.r;
    return a / ((x1 - x0) * (y1 - y0));
}

bool overlap_free(const std::vector<Disc>& discs, double tolerance)
{
    if (discs.empty()) return true;
    double rmax = 0;
    for (const auto& d : discs) rmax = std::max(rmax, d.r);
    const double cell = 2 * rmax;
    std::map<std::pair<long, long>, std::vector<int>> cells;
    for (int k = 0; k < static_cast<int>(discs.size()); ++k)
        cells[{std::lround(std::floor(discs[k].x / cell)), std::lround(std::floor(discs[k].y / cell))}].push_back(k);
    for (int k = 0; k < static_cast<int>(discs.size()); ++k) {
        const long cx = std::lround(std::floor(discs[k].x / cell)), cy = std::lround(std::floor(discs[k].y / cell));
        for (long a = cx - 1; a <= cx + 1; ++a)
            for (long b = cy - 1; b <= cy + 1; ++b) {
                auto it = cells.find({a, b});
                if (it == cells.end()) continue;
                for (int m : it->second) {
                    if (m <= k) continue;
                    const double d = std::hypot(discs[m].x - discs[k].x, discs[m].y - discs[k].y);
                    if (d < discs[m].r + discs[k].r - tolerance) return false;
                }
            }
    }
    return true;
}

}  // namespace stratadem
