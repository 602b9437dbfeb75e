#include "core/geometry/deposition.hpp"

#include "core/geometry/cell_key.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <unordered_map>

namespace stratadem {
namespace {

//! Discs hashed in square cells, for overlap checks and local searches.
class DiscGrid {
public:
    DiscGrid(double cell, double x0) : cell_(cell), x0_(x0) {}
    void add(const Disc& d, int index) { cells_[key(cx(d.x), cy(d.y))].push_back(index); }
    //! Calls fn(index) for every disc whose cell is within `reach` of (x, y).
    template <class Fn> void near(double x, double y, double reach, Fn&& fn) const
    {
        const long a0 = cx(x - reach), a1 = cx(x + reach), b0 = cy(y - reach), b1 = cy(y + reach);
        for (long a = a0; a <= a1; ++a)
            for (long b = b0; b <= b1; ++b) {
                auto it = cells_.find(key(a, b));
                if (it == cells_.end()) continue;
                for (int i : it->second) fn(i);
            }
    }

private:
    long cx(double x) const { return static_cast<long>(std::floor((x - x0_) / cell_)); }
    long cy(double y) const { return static_cast<long>(std::floor(y / cell_)); }
    static long long key(long a, long b) { return cell_key(a, b); }
    double cell_, x0_;
    std::unordered_map<long long, std::vector<int>> cells_;
};

//! A resting spot for a disc of one radius class.
struct Candidate {
    double y = std::numeric_limits<double>::infinity(), x = 0;
    bool operator>(const Candidate& o) const { return y > o.y || (y == o.y && x > o.x); }
};
using MinHeap = std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>>;

//! Keeps, for every radius class, a heap of resting spots. A spot is created when one of its
//! supports is placed, and can only become invalid (overlapped by a later disc, since nothing moves
//! during deposition), so stale spots are dropped lazily when they reach the top of the heap.
class Depositor {
public:
    Depositor(const std::vector<Disc>& existing, const DepositionLimits& lim, const std::vector<double>& sizes)
        : discs_(existing), lim_(lim), sizes_(sizes), heaps_(sizes.size())
    {
        rmax_ = *std::max_element(sizes.begin(), sizes.end());
        for (const auto& d : existing) rmax_ = std::max(rmax_, d.r);
        grid_ = std::make_unique<DiscGrid>(2.0 * rmax_, lim.x_left);
        for (int i = 0; i < static_cast<int>(discs_.size()); ++i) grid_->add(discs_[i], i);
        for (int i : surface_discs()) add_spots(i);
    }

    //! Lowest valid spot for radius class k (y = inf when none is left).
    Candidate lowest(std::size_t k)
    {
        MinHeap& h = heaps_[k];
        while (!h.empty() && overlaps(h.top().x, h.top().y, sizes_[k])) h.pop();
        return h.empty() ? Candidate{} : h.top();
    }

    void place(std::size_t k, const Candidate& c)
    {
        heaps_[k].pop();
        discs_.push_back({c.x, c.y, sizes_[k]});
        const int i = static_cast<int>(discs_.size()) - 1;
        grid_->add(discs_[i], i);
        add_spots(i);
    }

private:
    //! Every resting spot that disc a supports (with a neighbour or a side wall), for every class.
    void add_spots(int ia)
    {
        const Disc& a = discs_[ia];
        for (std::size_t k = 0; k < sizes_.size(); ++k) {
            const double r = sizes_[k];
            auto consider = [&](double x, double y) {
                if (y + r > lim_.sea_level + 1e-12 || x < lim_.x_left + r || x > lim_.x_right - r) return;
                if (!overlaps(x, y, r)) heaps_[k].push({y, x});
            };
            wall_spot(a, r, lim_.x_left + r, consider);
            wall_spot(a, r, lim_.x_right - r, consider);
            grid_->near(a.x, a.y, a.r + 2 * r + rmax_, [&](int ib) {
                if (ib == ia) return;
                double x, y;
                if (saddle(a, discs_[ib], r, x, y)) consider(x, y);
            });
        }
    }

    template <class Fn> static void wall_spot(const Disc& a, double r, double x, Fn&& consider)
    {
        const double dx = x - a.x, reach = a.r + r;
        if (std::abs(dx) >= reach) return;
        consider(x, a.y + std::sqrt(reach * reach - dx * dx));
    }

    //! Upper point touching both a and b, lying horizontally between them (a stable rest).
    static bool saddle(const Disc& a, const Disc& b, double r, double& x, double& y)
    {
        const double ra = a.r + r, rb = b.r + r;
        const double dx = b.x - a.x, dy = b.y - a.y;
        const double d2 = dx * dx + dy * dy, d = std::sqrt(d2);
        if (d >= ra + rb || d <= std::abs(ra - rb) || d == 0) return false;
        const double along = (ra * ra - rb * rb + d2) / (2 * d);
        const double h = std::sqrt(std::max(ra * ra - along * along, 0.0));
        const double mx = a.x + along * dx / d, my = a.y + along * dy / d;
        // of the two intersections, the upper one
        const double x1 = mx - h * dy / d, y1 = my + h * dx / d;
        const double x2 = mx + h * dy / d, y2 = my - h * dx / d;
        x = y1 >= y2 ? x1 : x2;
        y = y1 >= y2 ? y1 : y2;
        return x >= std::min(a.x, b.x) && x <= std::max(a.x, b.x);
    }

    bool overlaps(double x, double y, double r) const
    {
        bool hit = false;
        grid_->near(x, y, r + rmax_, [&](int i) {
            if (hit) return;
            const Disc& d = discs_[i];
            const double lim = d.r + r - lim_.overlap_tolerance;
            const double ex = d.x - x, ey = d.y - y;
            if (ex * ex + ey * ey < lim * lim) hit = true;
        });
        return hit;
    }

    //! Existing discs that may support a new one: within 2.5 r_max of the lowest top in their
    //! neighbourhood (columns r_max/2 wide, 2 r_max around). Buried ones only cost time.
    std::vector<int> surface_discs() const
    {
        const double bin = 0.5 * rmax_;
        const int nbins = static_cast<int>(std::ceil((lim_.x_right - lim_.x_left) / bin)) + 1;
        auto bin_of = [&](double x) { return std::clamp(static_cast<int>((x - lim_.x_left) / bin), 0, nbins - 1); };
        std::vector<double> top(nbins, -std::numeric_limits<double>::infinity());
        // a disc is the top of every column its width covers (centres alone leave gaps in rows)
        for (const Disc& d : discs_)
            for (int b = bin_of(d.x - d.r); b <= bin_of(d.x + d.r); ++b) top[b] = std::max(top[b], d.y + d.r);
        const int reach = 4;
        std::vector<int> out;
        for (int i = 0; i < static_cast<int>(discs_.size()); ++i) {
            const Disc& d = discs_[i];
            const int b = bin_of(d.x);
            double floor = std::numeric_limits<double>::infinity();
            for (int c = std::max(0, b - reach); c <= std::min(nbins - 1, b + reach); ++c)
                if (std::isfinite(top[c])) floor = std::min(floor, top[c]);
            if (d.y + d.r >= floor - 2.5 * rmax_) out.push_back(i);
        }
        return out;
    }

    std::vector<Disc> discs_;
    DepositionLimits lim_;
    std::vector<double> sizes_;
    std::vector<MinHeap> heaps_;
    double rmax_ = 0;
    std::unique_ptr<DiscGrid> grid_;
};

}  // namespace

std::vector<Disc> deposit(const std::vector<Disc>& existing, const DepositionLimits& limits,
                          const std::vector<double>& sizes, const std::function<std::size_t()>& next_class,
                          std::size_t max_discs)
{
    if (sizes.empty()) return {};
    Depositor dep(existing, limits, sizes);
    const std::size_t smallest = static_cast<std::size_t>(std::min_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::vector<Disc> placed;
    while (placed.size() < max_discs) {
        std::size_t k = next_class();
        Candidate c = dep.lowest(k);
        if (!std::isfinite(c.y) && k != smallest) {
            k = smallest;
            c = dep.lowest(k);
        }
        if (!std::isfinite(c.y)) break;
        dep.place(k, c);
        placed.push_back({c.x, c.y, sizes[k]});
    }
    return placed;
}

}  // namespace stratadem
