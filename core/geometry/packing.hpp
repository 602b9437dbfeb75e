#pragma once
//! \file packing.hpp  Initial particle arrangements: random polydisperse packs and hexagonal blocks.
#include "core/geometry/random.hpp"

#include <vector>

namespace stratadem {

//! A disc: centre (m) and radius (m).
struct Disc {
    double x = 0, y = 0, r = 0;
};

//! Radius of one draw: `classes` equally spaced sizes in [rmin, rmax] with equal probability,
//! or uniform in [rmin, rmax] when classes == 0.
double draw_radius(Random& rng, double rmin, double rmax, int classes);

//! The radius sizes of `classes` equally spaced classes in [rmin, rmax]; for classes == 0
//! (continuous radii) 8 classes stand in, where a finite set is needed (deposition).
std::vector<double> radius_sizes(double rmin, double rmax, int classes);

//! Radius classes drawn with probability proportional to 1/r: for the paper's 6.25-15.625 m in
//! four classes the mean radius is 9.74 m (the paper: "average radius c. 9.5 m") and a 6.25 x
//! 2.77 km section holds about 44,000 elements (the paper: c. 46,000).
class RadiusDraw {
public:
    RadiusDraw(double rmin, double rmax, int classes);
    const std::vector<double>& sizes() const { return sizes_; }
    //! Index of the class of the next disc.
    std::size_t next(Random& rng) const;
    double mean() const;

private:
    std::vector<double> sizes_, cumulative_;
};

//! A loose, overlap-free pack of random radii in rows, to be settled under gravity into the box
//! [x0, x1] x [y0, ...]. It holds enough disc area to fill the box to `fill` (area fraction) up to
//! y1 once settled, so it starts taller than the box. Deterministic for a seed.
std::vector<Disc> loose_pack(double x0, double y0, double x1, double y1, double rmin, double rmax, int classes,
                             double fill, Random& rng);

//! A regular hexagonal block: `rows` rows of `cols` touching discs of radius r, rows along x,
//! odd rows shifted by r; first centre at origin.
std::vector<Disc> hex_block(int rows, int cols, double r, double ox, double oy);

//! Area fraction of the discs whose centres lie in [x0, x1] x [y0, y1] (disc area over box area).
double area_fraction(const std::vector<Disc>& discs, double x0, double y0, double x1, double y1);

//! True when no two discs overlap by more than tolerance (m). O(n log n) by cell binning.
bool overlap_free(const std::vector<Disc>& discs, double tolerance);

}  // namespace stratadem
