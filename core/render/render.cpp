//! \file render.cpp  Cairo drawing of a Frame: discs by package/layer, scale bar, title, overlays.
#include "core/render/render.hpp"

#include "core/io/atomic_file.hpp"
#include "core/render/cairo_draw.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include <unistd.h>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

constexpr std::uint32_t yellow = 0xf2d16b, red = 0xc8553d, green = 0x6a994e, blue = 0x3d6fb6;
constexpr std::uint32_t grey_light = 0xa6a6a6, grey_dark = 0x858585;
constexpr std::uint32_t sea_blue = 0x1f5fa8;  //!< the sea-level overlay
constexpr std::uint32_t ink = figure_ink;     //!< text, scale bar, broken bonds
constexpr double pi = 3.14159265358979323846;
constexpr int max_image_side = 32767;  //!< Cairo's limit for an image surface

//! Layout constants, as fractions of the image width.
struct Style {
    double margin, title_px, label_px, title_band, bottom_band;
    explicit Style(int width)
        : margin(std::round(0.03 * width)), title_px(std::max(12.0, width / 55.0)),
          label_px(std::max(10.0, width / 80.0)), title_band(2.0 * title_px), bottom_band(3.0 * label_px)
    {
    }
};

int floor_mod(int a, int n)
{
    const int m = a % n;
    return m < 0 ? m + n : m;
}

//! Package index used for colouring: 0 pregrowth, 1 early, 2 late (anything above counts as late).
int package_bucket(int package)
{
    return std::clamp(package, 0, 2);
}

//! Largest 1, 2 or 5 x 10^k not above `limit` (> 0).
double round_length(double limit)
{
    const double p = std::pow(10.0, std::floor(std::log10(limit)));
    for (const double m : {5.0, 2.0, 1.0})
        if (m * p <= limit) return m * p;
    return p;
}

std::string format_length(double metres)
{
    char buf[32];
    if (metres >= 1000.0)
        std::snprintf(buf, sizeof buf, "%g km", metres / 1000.0);
    else
        std::snprintf(buf, sizeof buf, "%g m", metres);
    return buf;
}

//! Lowest layer id of each package bucket among the free particles (0 where a package is absent).
std::array<int, 3> first_layers(const Frame& f)
{
    std::array<int, 3> lo{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                          std::numeric_limits<int>::max()};
    for (std::size_t i = 0; i < f.x.size(); ++i)
        if (f.body[i] < 0) lo[package_bucket(f.package[i])] = std::min(lo[package_bucket(f.package[i])], f.layer[i]);
    for (int& l : lo)
        if (l == std::numeric_limits<int>::max()) l = 0;
    return lo;
}

void draw_discs(cairo_t* cr, const Frame& f, const WorldToPixel& t, const RenderOptions& o)
{
    // one path per colour (kinematic ones first, free ones on top): far fewer fills than one per disc
    const auto lo = first_layers(f);
    std::map<std::pair<bool, std::uint32_t>, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        if (f.body[i] >= 0 && !o.bodies) continue;
        const int in_package = f.layer[i] - lo[package_bucket(f.package[i])];
        groups[{f.body[i] < 0, particle_colour(f.package[i], in_package, f.body[i])}].push_back(i);
    }
    for (const auto& [key, members] : groups) {
        cairo_new_path(cr);
        for (const std::size_t i : members) {
            cairo_new_sub_path(cr);
            cairo_arc(cr, t.px(f.x[i]), t.py(f.y[i]), f.radius[i] * t.scale, 0.0, 2.0 * pi);
        }
        set_colour(cr, key.second);
        cairo_fill(cr);
    }
}

void draw_broken_bonds(cairo_t* cr, const Frame& f, const WorldToPixel& t)
{
    std::unordered_map<std::int64_t, std::size_t> index;
    index.reserve(f.id.size());
    for (std::size_t i = 0; i < f.id.size(); ++i) index.emplace(f.id[i], i);
    double mean_r = 0;
    for (const double r : f.radius) mean_r += r;
    mean_r /= static_cast<double>(f.radius.size());

    cairo_new_path(cr);
    for (std::size_t b = 0; b < f.bond_a.size(); ++b) {
        if (!f.bond_broken[b]) continue;
        const auto a = index.find(f.bond_a[b]), c = index.find(f.bond_b[b]);
        if (a == index.end() || c == index.end()) continue;
        cairo_move_to(cr, t.px(f.x[a->second]), t.py(f.y[a->second]));
        cairo_line_to(cr, t.px(f.x[c->second]), t.py(f.y[c->second]));
    }
    set_colour(cr, ink);
    cairo_set_line_width(cr, std::max(0.75, 0.3 * mean_r * t.scale));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_stroke(cr);
}

//! Scale bar (two halves, dark and white, outlined) with its length to the right, under the section.
void draw_scale_bar(cairo_t* cr, const WorldToPixel& t, const Style& s)
{
    const double length = round_length(t.plot_width / t.scale / 4.0);  // at most 1/4 of the section's width
    const double x0 = t.left, len_px = length * t.scale, bar_h = std::max(4.0, 0.45 * s.label_px);
    const double y_mid = t.height - s.bottom_band / 2.0;
    cairo_rectangle(cr, x0, y_mid - bar_h / 2, len_px / 2, bar_h);
    set_colour(cr, ink);
    cairo_fill(cr);
    cairo_rectangle(cr, x0, y_mid - bar_h / 2, len_px, bar_h);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    draw_text(cr, format_length(length), s.label_px, x0 + len_px + 0.6 * s.label_px, y_mid, 0.0);
}

//! A dashed line from (x0, y0) to (x1, y1), pixels.
void draw_dashed(cairo_t* cr, double x0, double y0, double x1, double y1, std::uint32_t colour, double width)
{
    const double dash[] = {3.0 * width, 2.0 * width};
    cairo_save(cr);
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_width(cr, width);
    set_colour(cr, colour);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
    cairo_restore(cr);
}

void draw_overlays(cairo_t* cr, const Frame& f, const WorldToPixel& t, const RenderOptions& o, const Style& s)
{
    const double width = std::max(1.5, s.label_px / 6.0);
    if (std::isfinite(o.fault_x0))
        draw_dashed(cr, t.px(o.fault_x0), t.py(o.fault_y0), t.px(o.fault_x1), t.py(o.fault_y1), ink, width);
    if (o.sea_level && std::isfinite(f.sea_level)) {
        const double y = t.py(f.sea_level);
        draw_dashed(cr, t.left, y, t.left + t.plot_width, y, sea_blue, width);
        draw_text(cr, "sea level", s.label_px, t.left + 0.5 * s.label_px, y - 0.8 * s.label_px, 0.0);
    }
}

//! The legend, right-aligned in the band under the section: two swatches (a package's pair of layer
//! colours) and a name for each package present among the free particles, and the basement if drawn.
void draw_legend(cairo_t* cr, const Frame& f, const WorldToPixel& t, const RenderOptions& o, const Style& s)
{
    std::array<bool, 3> present{false, false, false};
    bool basement = false;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        if (f.body[i] >= 0)
            basement = basement || o.bodies;
        else
            present[package_bucket(f.package[i])] = true;
    }
    struct Entry {
        std::uint32_t a, b;
        const char* name;
    };
    std::vector<Entry> entries;
    const char* names[3] = {"pregrowth", "early growth", "late growth"};
    for (int p = 0; p < 3; ++p)
        if (present[p]) entries.push_back({particle_colour(p, 0, -1), particle_colour(p, 2, -1), names[p]});
    if (basement) entries.push_back({particle_colour(0, 0, 0), particle_colour(0, 0, 1), "basement"});
    const double box = 0.9 * s.label_px, gap = 0.6 * s.label_px, y_mid = t.height - s.bottom_band / 2.0;
    double x = t.left + t.plot_width;  // right edge; entries are laid out from the last one leftwards
    for (auto e = entries.rbegin(); e != entries.rend(); ++e) {
        draw_text(cr, e->name, s.label_px, x, y_mid, 1.0);  // right edge at x
        x -= text_width(cr, e->name, s.label_px) + gap;
        for (const std::uint32_t c : {e->b, e->a}) {
            x -= box;
            cairo_rectangle(cr, x, y_mid - box / 2, box, box);
            set_colour(cr, c);
            cairo_fill_preserve(cr);
            set_colour(cr, ink);
            cairo_set_line_width(cr, 0.5);
            cairo_stroke(cr);
        }
        x -= 2.0 * gap;
    }
}

void draw_figure(cairo_t* cr, const Frame& f, const WorldToPixel& t, const RenderOptions& o)
{
    const Style s(t.width);
    set_colour(cr, 0xffffff);
    cairo_paint(cr);
    cairo_save(cr);
    cairo_rectangle(cr, t.left, t.top, t.plot_width, t.plot_height);
    cairo_clip(cr);
    draw_discs(cr, f, t, o);
    if (o.broken_bonds) draw_broken_bonds(cr, f, t);
    draw_overlays(cr, f, t, o, s);
    cairo_restore(cr);
    draw_scale_bar(cr, t, s);
    if (o.legend) draw_legend(cr, f, t, o, s);
    draw_text(cr, o.title.empty() ? figure_title(o.scene, f) : o.title, s.title_px, t.width / 2.0,
              s.margin / 2.0 + s.title_band / 2.0, 0.5);
}

struct CairoDeleter {
    void operator()(cairo_t* cr) const { cairo_destroy(cr); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

//! Draws into a PNG or SVG temp file and renames it to `path`; the temp file never outlives a failure.
void write_figure(const std::string& path, bool svg, const Frame& f, const WorldToPixel& t, const RenderOptions& o)
{
    const fs::path dir = fs::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::is_directory(dir, ec))
        throw std::runtime_error("cannot write figure '" + path + "': directory '" + dir.string() + "' does not exist");
    const std::string temp = temp_path_for(path);
    cairo_status_t status;
    try {
        std::unique_ptr<cairo_surface_t, CairoDeleter> surface(
            svg ? cairo_svg_surface_create(temp.c_str(), t.width, t.height)
                : cairo_image_surface_create(CAIRO_FORMAT_RGB24, t.width, t.height));
        if (svg) cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
        {
            std::unique_ptr<cairo_t, CairoDeleter> cr(cairo_create(surface.get()));
            draw_figure(cr.get(), f, t, o);
            status = cairo_status(cr.get());
        }
        if (status == CAIRO_STATUS_SUCCESS) {
            if (svg)
                cairo_surface_finish(surface.get());
            else
                status = cairo_surface_write_to_png(surface.get(), temp.c_str());
        }
        if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface.get());
    } catch (...) {
        ::unlink(temp.c_str());
        throw;
    }
    if (status != CAIRO_STATUS_SUCCESS) {
        ::unlink(temp.c_str());
        throw std::runtime_error("cannot write figure '" + path + "': " + cairo_status_to_string(status));
    }
    commit_temp(temp, path);
}

}  // namespace

std::string figure_title(const std::string& scene, const Frame& f)
{
    char buf[64];
    std::string what;
    if (f.slip != 0.0) {
        std::snprintf(buf, sizeof buf, std::fabs(f.slip) >= 10.0 ? "slip %.0f m" : "slip %.3g m", f.slip);
        what = buf;
    } else {
        std::snprintf(buf, sizeof buf, "t = %.4g s", f.time);
        what = f.label.empty() ? std::string(buf) : f.label + ", " + buf;
    }
    return scene.empty() ? what : scene + ": " + what;
}

std::uint32_t particle_colour(int package, int layer_in_package, int body)
{
    if (body >= 0) return body % 2 == 0 ? grey_light : grey_dark;
    const bool second = floor_mod(layer_in_package, 4) >= 2;  // layers 0,1 first colour; 2,3 second; ...
    switch (package_bucket(package)) {
    case 0:
        return second ? red : yellow;
    case 1:
        return second ? red : green;
    default:
        return second ? blue : yellow;
    }
}

WorldToPixel figure_layout(const Frame& f, const RenderOptions& o)
{
    const std::size_t n = f.x.size();
    if (n == 0) throw std::invalid_argument("render: the frame has no particles");
    for (const std::size_t m : {f.y.size(), f.radius.size(), f.layer.size(), f.package.size(), f.body.size()})
        if (m != n) throw std::invalid_argument("render: per-particle vectors of the frame differ in length");
    if (o.width_px < 100 || o.width_px > max_image_side)
        throw std::invalid_argument("render: width_px must be between 100 and 32767, got " +
                                    std::to_string(o.width_px));

    double x0 = o.x_min, x1 = o.x_max, y0 = o.y_min, y1 = o.y_max;
    if (!(x1 > x0)) {
        x0 = y0 = std::numeric_limits<double>::infinity();
        x1 = y1 = -x0;
        for (std::size_t i = 0; i < n; ++i) {
            x0 = std::min(x0, f.x[i] - f.radius[i]);
            x1 = std::max(x1, f.x[i] + f.radius[i]);
            y0 = std::min(y0, f.y[i] - f.radius[i]);
            y1 = std::max(y1, f.y[i] + f.radius[i]);
        }
        const double pad = 0.02 * std::max(x1 - x0, y1 - y0);
        x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    }
    if (!(x1 > x0) || !(y1 >= y0) || !std::isfinite(x1 - x0) || !std::isfinite(y1 - y0))
        throw std::invalid_argument("render: the frame's extent is empty or not finite");

    const Style s(o.width_px);
    WorldToPixel t;
    t.width = o.width_px;
    t.scale = (o.width_px - 2.0 * s.margin) / (x1 - x0);
    t.x_min = x0;
    t.y_max = y1;
    t.left = s.margin;
    t.top = s.margin / 2.0 + s.title_band;
    t.plot_width = (x1 - x0) * t.scale;
    t.plot_height = (y1 - y0) * t.scale;
    const double height = std::ceil(t.top + t.plot_height + s.bottom_band);
    if (height > max_image_side)
        throw std::invalid_argument("render: the section is too tall for its width (image height " +
                                    std::to_string(static_cast<long long>(height)) + " px)");
    t.height = static_cast<int>(height);
    return t;
}

std::string svg_path_for(const std::string& png_path)
{
    return fs::path(png_path).replace_extension(".svg").string();
}

void render_frame(const Frame& frame, const std::string& out_path, const RenderOptions& options)
{
    if (fs::path(out_path).extension() != ".png")
        throw std::invalid_argument("render: output '" + out_path + "' must end in .png");
    const WorldToPixel t = figure_layout(frame, options);
    if (options.broken_bonds && (frame.id.size() != frame.x.size() || frame.bond_b.size() != frame.bond_a.size() ||
                                 frame.bond_broken.size() != frame.bond_a.size()))
        throw std::invalid_argument("render: the frame's id or bond vectors have inconsistent lengths");
    write_figure(out_path, false, frame, t, options);
    if (options.svg) write_figure(svg_path_for(out_path), true, frame, t, options);
}

RgbImage read_png(const std::string& path)
{
    std::unique_ptr<cairo_surface_t, CairoDeleter> s(cairo_image_surface_create_from_png(path.c_str()));
    const cairo_status_t status = cairo_surface_status(s.get());
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot read PNG '" + path + "': " + cairo_status_to_string(status));
    cairo_surface_flush(s.get());
    RgbImage img;
    img.width = cairo_image_surface_get_width(s.get());
    img.height = cairo_image_surface_get_height(s.get());
    const int stride = cairo_image_surface_get_stride(s.get());
    const unsigned char* data = cairo_image_surface_get_data(s.get());
    img.rgb.resize(static_cast<std::size_t>(img.width) * img.height);
    for (int y = 0; y < img.height; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
        for (int x = 0; x < img.width; ++x) img.rgb[static_cast<std::size_t>(y) * img.width + x] = row[x] & 0xffffff;
    }
    return img;
}

}  // namespace stratadem
