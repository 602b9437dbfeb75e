#pragma once
//! \file packing.hpp  Initial particle arrangements: random polydisperse packs and hexagonal blocks.
#include "core/random.hpp"

#include <vector>

namespace stratadem {

//! A disc: centre (m) and radius (m).
struct Disc {
    double x = 0, y = 0, r = 0;
};

//! Radius of one draw: `classes` equally spaced sizes in [rmin, rmax] with equal probability,
//! or uniform in [rmin, rmax] when classes == 0.
double draw_radius(Random& rng, double rmin, double rmax, int classes);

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

} // namespace stratadem
