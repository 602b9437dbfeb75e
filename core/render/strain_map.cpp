//! \file strain_map.cpp  Cairo drawing of particle strain maps (γ and dilatation panels).
#include "core/render/strain_map.hpp"

#include "core/io/atomic_file.hpp"
#include "core/render/cairo_draw.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include <unistd.h>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr std::uint32_t ink = figure_ink, nan_grey = 0xd9d9d9;

struct Rgb {
    double r, g, b;
};

std::uint32_t pack(Rgb c)
{
    auto q = [](double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
    return (q(c.r) << 16) | (q(c.g) << 8) | q(c.b);
}

//! Piecewise-linear colour ramp through `stops` (equally spaced over [0, 1]).
std::uint32_t ramp(double t, const std::vector<Rgb>& stops)
{
    t = std::clamp(t, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
    const std::size_t k = std::min(stops.size() - 2, static_cast<std::size_t>(std::floor(t)));
    const double f = t - static_cast<double>(k);
    const Rgb a = stops[k], b = stops[k + 1];
    return pack({a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)});
}

double round_length(double limit)
{
    const double p = std::pow(10.0, std::floor(std::log10(limit)));
    for (const double m : {5.0, 2.0, 1.0})
        if (m * p <= limit) return m * p;
    return p;
}

std::string fmt(const char* f, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

struct CairoDeleter {
    void operator()(cairo_t* cr) const { cairo_destroy(cr); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

struct Layout {
    double scale = 1, x_min = 0, y_max = 0;
    double left = 0, bar_w = 0, title_px = 0, label_px = 0;
    double title_band = 0, panel_h = 0, gap = 0, bottom_band = 0, plot_w = 0;
    int width = 0, height = 0;
    double panel_top(int k) const { return title_band + k * (panel_h + gap); }
};

}  // namespace

std::uint32_t gamma_colour(double gamma, double gamma_max)
{
    if (!std::isfinite(gamma)) return nan_grey;
    static const std::vector<Rgb> stops{{1, 1, 1}, {1, 0.85, 0.35}, {0.85, 0.2, 0.1}, {0.25, 0.02, 0.05}};
    return ramp(gamma / (gamma_max > 0 ? gamma_max : 1.0), stops);
}

std::uint32_t dilatation_colour(double d, double d_max)
{
    if (!std::isfinite(d)) return nan_grey;
    static const std::vector<Rgb> stops{{0.13, 0.3, 0.65}, {1, 1, 1}, {0.75, 0.15, 0.12}};
    const double m = d_max > 0 ? d_max : 1.0;
    return ramp(0.5 + 0.5 * d / m, stops);
}

void render_strain_map(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
                       const std::vector<double>& gamma, const std::vector<double>& dilatation,
                       const std::string& png_path, const StrainMapOptions& o)
{
    const std::size_t n = x.size();
    if (n == 0) throw std::invalid_argument("strain map: no particles");
    for (const std::size_t m : {y.size(), radius.size(), gamma.size(), dilatation.size()})
        if (m != n) throw std::invalid_argument("strain map: per-particle vectors differ in length");
    if (fs::path(png_path).extension() != ".png")
        throw std::invalid_argument("strain map: output '" + png_path + "' must end in .png");
    if (o.width_px < 100 || o.width_px > 8000)
        throw std::invalid_argument("strain map: width_px must be between 100 and 8000");

    double x0 = o.x_min, x1 = o.x_max, y0 = o.y_min, y1 = o.y_max;
    if (!(x1 > x0)) {
        x0 = y0 = std::numeric_limits<double>::infinity();
        x1 = y1 = -x0;
        for (std::size_t i = 0; i < n; ++i) {
            x0 = std::min(x0, x[i] - radius[i]);
            x1 = std::max(x1, x[i] + radius[i]);
            y0 = std::min(y0, y[i] - radius[i]);
            y1 = std::max(y1, y[i] + radius[i]);
        }
        const double pad = 0.02 * std::max(x1 - x0, y1 - y0);
        x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    }
    if (!(x1 > x0) || !(y1 > y0) || !std::isfinite(x1 - x0) || !std::isfinite(y1 - y0))
        throw std::invalid_argument("strain map: the extent is empty or not finite");

    Layout L;
    L.width = o.width_px;
    const double margin = std::round(0.03 * L.width);
    L.title_px = std::max(12.0, L.width / 55.0);
    L.label_px = std::max(10.0, L.width / 80.0);
    L.title_band = margin / 2 + 2.0 * L.title_px;
    L.bar_w = std::max(40.0, 0.12 * L.width);  // colour bar column on the right
    L.left = margin;
    L.plot_w = L.width - 2 * margin - L.bar_w;
    L.scale = L.plot_w / (x1 - x0);
    L.x_min = x0;
    L.y_max = y1;
    L.panel_h = (y1 - y0) * L.scale;
    L.gap = 2.0 * L.label_px;
    L.bottom_band = 3.0 * L.label_px;
    const double h = std::ceil(L.title_band + 2 * L.panel_h + L.gap + L.bottom_band);
    if (h > 32767) throw std::invalid_argument("strain map: the section is too tall for its width");
    L.height = static_cast<int>(h);

    const fs::path dir = fs::path(png_path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::is_directory(dir, ec))
        throw std::runtime_error("cannot write strain map '" + png_path + "': directory '" + dir.string() +
                                 "' does not exist");
    const std::string temp = temp_path_for(png_path);
    cairo_status_t status;
    {
        std::unique_ptr<cairo_surface_t, CairoDeleter> surface(
            cairo_image_surface_create(CAIRO_FORMAT_RGB24, L.width, L.height));
        {
            std::unique_ptr<cairo_t, CairoDeleter> crp(cairo_create(surface.get()));
            cairo_t* cr = crp.get();
            set_colour(cr, 0xffffff);
            cairo_paint(cr);
            for (int k = 0; k < 2; ++k) {
                const double top = L.panel_top(k);
                auto px = [&](double wx) { return L.left + (wx - L.x_min) * L.scale; };
                auto py = [&](double wy) { return top + (L.y_max - wy) * L.scale; };
                cairo_save(cr);
                cairo_rectangle(cr, L.left, top, L.plot_w, L.panel_h);
                cairo_clip(cr);
                std::map<std::uint32_t, std::vector<std::size_t>> groups;
                for (std::size_t i = 0; i < n; ++i)
                    groups[k == 0 ? gamma_colour(gamma[i], o.gamma_max)
                                  : dilatation_colour(dilatation[i], o.dilatation_max)]
                        .push_back(i);
                for (const auto& [colour, members] : groups) {
                    cairo_new_path(cr);
                    for (const std::size_t i : members) {
                        cairo_new_sub_path(cr);
                        cairo_arc(cr, px(x[i]), py(y[i]), radius[i] * L.scale, 0.0, 2.0 * pi);
                    }
                    set_colour(cr, colour);
                    cairo_fill(cr);
                }
                cairo_restore(cr);
                cairo_rectangle(cr, L.left, top, L.plot_w, L.panel_h);
                set_colour(cr, 0x808080);
                cairo_set_line_width(cr, 1.0);
                cairo_stroke(cr);
                // colour bar
                const double bx = L.left + L.plot_w + 0.15 * L.bar_w, bw = 0.18 * L.bar_w;
                const double by = top + 0.1 * L.panel_h, bh = 0.8 * L.panel_h;
                const int steps = 64;
                for (int s = 0; s < steps; ++s) {
                    const double t = (s + 0.5) / steps;  // 0 at the bottom
                    const std::uint32_t c = k == 0
                                                ? gamma_colour(t * o.gamma_max, o.gamma_max)
                                                : dilatation_colour((2 * t - 1) * o.dilatation_max, o.dilatation_max);
                    cairo_rectangle(cr, bx, by + bh * (1 - (s + 1.0) / steps), bw, bh / steps + 0.5);
                    set_colour(cr, c);
                    cairo_fill(cr);
                }
                cairo_rectangle(cr, bx, by, bw, bh);
                set_colour(cr, ink);
                cairo_stroke(cr);
                const double lo = k == 0 ? 0.0 : -o.dilatation_max, hi = k == 0 ? o.gamma_max : o.dilatation_max;
                const double tx = bx + bw + 0.4 * L.label_px;
                draw_text(cr, fmt(k == 0 ? "%.2g" : "%+.2g", hi), L.label_px, tx, by, 0.0);
                draw_text(cr, fmt("%.2g", 0.5 * (lo + hi)), L.label_px, tx, by + bh / 2, 0.0);
                draw_text(cr, fmt(k == 0 ? "%.2g" : "%+.2g", lo), L.label_px, tx, by + bh, 0.0);
                draw_text(cr, k == 0 ? "max shear strain" : "dilatation", L.label_px, L.left + 0.5 * L.label_px,
                          top + 0.9 * L.label_px, 0.0);
            }
            // scale bar
            const double length = round_length(L.plot_w / L.scale / 4.0);
            const double len_px = length * L.scale, bar_h = std::max(4.0, 0.45 * L.label_px);
            const double y_mid = L.height - L.bottom_band / 2.0;
            cairo_rectangle(cr, L.left, y_mid - bar_h / 2, len_px / 2, bar_h);
            set_colour(cr, ink);
            cairo_fill(cr);
            cairo_rectangle(cr, L.left, y_mid - bar_h / 2, len_px, bar_h);
            cairo_set_line_width(cr, 1.0);
            cairo_stroke(cr);
            draw_text(cr, length >= 1000 ? fmt("%g km", length / 1000) : fmt("%g m", length), L.label_px,
                      L.left + len_px + 0.6 * L.label_px, y_mid, 0.0);
            draw_text(cr, o.title, L.title_px, L.width / 2.0, margin / 2 + L.title_px, 0.5);
            status = cairo_status(cr);
        }
        if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_write_to_png(surface.get(), temp.c_str());
    }
    if (status != CAIRO_STATUS_SUCCESS) {
        ::unlink(temp.c_str());
        throw std::runtime_error("cannot write strain map '" + png_path + "': " + cairo_status_to_string(status));
    }
    commit_temp(temp, png_path);
}

}  // namespace stratadem
