#pragma once
//! \file cairo_draw.hpp  Small Cairo drawing helpers shared by the figure and strain-map renderers.
#include <cairo.h>

#include <cstdint>
#include <string>

namespace stratadem {

//! Dark ink for text, scale bars and overlays (0xRRGGBB).
constexpr std::uint32_t figure_ink = 0x1a1a1a;

//! Sets the source colour from 0xRRGGBB.
void set_colour(cairo_t* cr, std::uint32_t rgb);

//! The width of `text`'s ink box at `size`, in the face draw_text() uses, pixels.
double text_width(cairo_t* cr, const std::string& text, double size);

//! Text in `figure_ink` whose ink box is placed at pixel x by `align` (0: left edge at x, 0.5:
//! centred, 1: right edge) and vertically centred on y_middle.
void draw_text(cairo_t* cr, const std::string& text, double size, double x, double y_middle, double align);

}  // namespace stratadem
