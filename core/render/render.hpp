#pragma once
//! \file render.hpp  Cross-section figures of a snapshot (PNG, optionally SVG) drawn with Cairo.
//!
//! Discs are drawn as filled circles at true scale (one metres-per-pixel factor for x and y; the image
//! height follows the data's aspect ratio) on a white background, coloured as in Hardy (2019):
//!   pregrowth (package 0)   layers in pairs: yellow, yellow, red, red, yellow, yellow, ...
//!   early growth (package 1) pairs of green / red;   late growth (package >= 2) pairs of yellow / blue;
//!   kinematic particles (body >= 0) grey (two shades alternating with the body index).
//! Within a package the pair index counts from the lowest layer id of that package present in the frame,
//! so it works whether growth layer ids are global (48, 49, ...) or restart at 0 in each package.
//! A title sits above the section (figure_title()); below it a distance scale bar (a round length: 1, 2 or
//! 5 x 10^k m) and a legend of the packages present (and the basement, when drawn). Optional overlays: the
//! sea level (dashed, from the frame) and the basement fault trace (dashed, from the options).
#include "core/io/snapshot_io.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace stratadem {

struct RenderOptions {
    int width_px = 1600;        //!< image width in pixels (the height follows from the data aspect)
    bool svg = false;           //!< also write an SVG next to the PNG (same name, extension ".svg")
    bool broken_bonds = false;  //!< overlay broken bonds as short dark lines between the particle centres
    bool bodies = true;         //!< draw the kinematic (body >= 0) particles; false leaves them out
    std::string title;          //!< "" = figure_title(scene, frame)
    std::string scene;          //!< the scene's name and resolution for the title, e.g. "flexural_slip (paper)"
    bool legend = true;         //!< a legend of the packages (and the basement) under the section
    bool sea_level = false;     //!< draw the frame's sea level (if it has one) as a dashed line, labelled
    //! The basement fault trace as a dashed line from (x0, y0) to (x1, y1), m; drawn when x0 is finite.
    double fault_x0 = std::numeric_limits<double>::quiet_NaN(), fault_y0 = 0, fault_x1 = 0, fault_y1 = 0;
    //! World window drawn, m. If x_max <= x_min (the default) it is the bounding box of all discs
    //! (kinematic ones included, so toggling `bodies` does not change the image size), padded by 2%.
    //! A run fixes it over all its snapshots so that every figure has the same size and scale.
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};

//! The figure's title: "SCENE: slip 750 m" (slip in whole metres from 10 m), or "SCENE: LABEL, t = 5 s"
//! when the frame has no slip; without a scene, the same without "SCENE: ".
std::string figure_title(const std::string& scene, const Frame& frame);

//! Colour of a particle as 0xRRGGBB: `layer_in_package` counts from 0 at the lowest layer of its package.
std::uint32_t particle_colour(int package, int layer_in_package, int body);

//! World (m, y up) to pixel (y down) transform of a figure, with the image size it implies.
struct WorldToPixel {
    double scale = 1;                        //!< pixels per metre, the same in x and y
    double x_min = 0, y_max = 0;             //!< world point drawn at (left, top)
    double left = 0, top = 0;                //!< pixel offset of the plot area (margins for the title and scale bar)
    double plot_width = 0, plot_height = 0;  //!< plot area, pixels (discs and bonds are clipped to it)
    int width = 0, height = 0;               //!< image size, pixels
    double px(double x) const { return left + (x - x_min) * scale; }
    double py(double y) const { return top + (y_max - y) * scale; }
};

//! The layout render_frame() uses for `frame` and `options`. Throws std::invalid_argument for a frame
//! without particles, per-particle vectors of different lengths, or width_px < 100.
WorldToPixel figure_layout(const Frame& frame, const RenderOptions& options);

//! Draws `frame` to the PNG file `out_path` (which must end in ".png"), and with options.svg also to the
//! same path with extension ".svg". Each file is written to a temp name and renamed into place, so a crash
//! never leaves a half-written figure. Throws std::invalid_argument (see figure_layout(), or a bad
//! extension) or std::runtime_error naming the path and the Cairo or file system error.
void render_frame(const Frame& frame, const std::string& out_path, const RenderOptions& options);

//! The SVG path render_frame() writes next to `png_path`.
std::string svg_path_for(const std::string& png_path);

//! A PNG read back as 0xRRGGBB pixels (alpha dropped), row-major from the top-left; for tests and checks.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint32_t> rgb;
    std::uint32_t at(int x, int y) const { return rgb[static_cast<std::size_t>(y) * width + x]; }
};
//! Throws std::runtime_error naming the path if it is not a readable PNG.
RgbImage read_png(const std::string& path);

}  // namespace stratadem
