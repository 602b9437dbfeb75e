#pragma once
//! \file strain_map.hpp  Maps of particle strain (max shear strain γ and dilatation) as a PNG, drawn with
//! Cairo: two panels stacked (γ on top, dilatation below), each disc at true scale coloured by its value
//! (γ: white -> yellow -> red -> black over [0, gamma_max]; dilatation: blue - white - red over
//! [-dilatation_max, +dilatation_max]; values beyond the range are clipped, NaN is light grey), each
//! panel with a colour bar and its label, a title above and a distance scale bar below.
#include <cstdint>
#include <string>
#include <vector>

namespace stratadem {

struct StrainMapOptions {
    int width_px = 1600;          //!< image width in pixels; the height follows from the data aspect
    std::string title;            //!< text above the maps
    double gamma_max = 0.5;       //!< top of the γ colour scale
    double dilatation_max = 0.1;  //!< ± range of the dilatation colour scale
    //! World window drawn, m. If x_max <= x_min it is the bounding box of the discs, padded by 2%.
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};

//! Colour (0xRRGGBB) of γ on the sequential scale, and of a dilatation on the diverging one.
std::uint32_t gamma_colour(double gamma, double gamma_max);
std::uint32_t dilatation_colour(double dilatation, double dilatation_max);

//! Writes the two-panel map to `png_path` (must end in ".png") through a temp file and an atomic rename.
//! All vectors have one entry per particle (positions and radius in m). Throws std::invalid_argument for
//! empty or inconsistent input, a bad extension or width (100..8000 px), std::runtime_error naming the
//! path for a Cairo or file system failure.
void render_strain_map(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
                       const std::vector<double>& gamma, const std::vector<double>& dilatation,
                       const std::string& png_path, const StrainMapOptions& options);

}  // namespace stratadem
