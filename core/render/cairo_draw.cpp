#include "core/render/cairo_draw.hpp"

namespace stratadem {

void set_colour(cairo_t* cr, std::uint32_t rgb)
{
    cairo_set_source_rgb(cr, ((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0);
}

namespace {
cairo_text_extents_t extents_of(cairo_t* cr, const std::string& text, double size)
{
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e;
}
}  // namespace

double text_width(cairo_t* cr, const std::string& text, double size)
{
    return extents_of(cr, text, size).width;
}

void draw_text(cairo_t* cr, const std::string& text, double size, double x, double y_middle, double align)
{
    const cairo_text_extents_t e = extents_of(cr, text, size);
    set_colour(cr, figure_ink);
    cairo_move_to(cr, x - e.x_bearing - align * e.width, y_middle - e.y_bearing - e.height / 2);
    cairo_show_text(cr, text.c_str());
}

}  // namespace stratadem
