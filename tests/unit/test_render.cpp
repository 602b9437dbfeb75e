// Figures: PNG/SVG output of a Frame, its colours and true scale, and the `render` command over a run directory.
#include "core/render/render.hpp"
#include "core/io/snapshot_io.hpp"
#include "experiments/commands/render.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace stratadem;

namespace {

using stratadem::testing::TempDir;

void add_disc(Frame& f, double x, double y, double r, int layer, int package, int body)
{
    f.x.push_back(x);
    f.y.push_back(y);
    f.vx.push_back(0);
    f.vy.push_back(0);
    f.radius.push_back(r);
    f.material.push_back(0);
    f.layer.push_back(layer);
    f.package.push_back(package);
    f.body.push_back(body);
    f.id.push_back(static_cast<std::int64_t>(f.id.size()) + 100);
}

//! 40 discs per row, 10 m apart: one kinematic row (bodies 0 | 1) under pregrowth layers 0-3, early growth
//! layers 4-7 and late growth layers 8-11 (global layer ids), one row per layer: 400 m x 130 m.
Frame layered_frame()
{
    Frame f;
    f.step = 1000;
    f.time = 12.5;
    f.slip = 750;
    f.label = "synthetic";
    f.material_names = {"rock"};
    for (int row = 0; row < 13; ++row)
        for (int k = 0; k < 40; ++k) {
            const int layer = row - 1;
            const int package = row == 0 ? 0 : (layer < 4 ? 0 : layer < 8 ? 1 : 2);
            add_disc(f, 5.0 + 10.0 * k, 5.0 + 10.0 * row, 5.0, row == 0 ? 0 : layer, package,
                     row == 0 ? (k < 20 ? 0 : 1) : -1);
        }
    return f;
}

std::string read_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t be32(const std::string& s, std::size_t at)
{
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
    return v;
}

std::uint32_t pixel_at(const RgbImage& img, const WorldToPixel& t, double x, double y)
{
    return img.at(static_cast<int>(std::floor(t.px(x))), static_cast<int>(std::floor(t.py(y))));
}

bool dark(std::uint32_t rgb)
{
    return ((rgb >> 16) & 0xff) < 80 && ((rgb >> 8) & 0xff) < 80 && (rgb & 0xff) < 80;
}

}  // namespace

TEST(Render, WritesPngOfLayoutSizeWithValidHeader)
{
    TempDir dir;
    const Frame f = layered_frame();
    RenderOptions o;
    o.width_px = 800;
    render_frame(f, dir.file("snap.png"), o);

    const std::string bytes = read_bytes(dir.file("snap.png"));
    ASSERT_GT(bytes.size(), 33u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");
    const WorldToPixel t = figure_layout(f, o);
    EXPECT_EQ(be32(bytes, 16), 800u);
    EXPECT_EQ(be32(bytes, 20), static_cast<std::uint32_t>(t.height));
    // the section is 400 m x 130 m: the image is wider than tall, with room for title and scale bar
    EXPECT_LT(t.height, 800);
    EXPECT_GT(t.height, static_cast<int>(130.0 * t.scale));

    const RgbImage img = read_png(dir.file("snap.png"));
    EXPECT_EQ(img.width, 800);
    EXPECT_EQ(img.height, t.height);
    EXPECT_EQ(dir.names(), (std::set<std::string>{"snap.png"}));  // no temp file left behind
}

TEST(Render, DiscCentresHaveTheirLayerColour)
{
    TempDir dir;
    const Frame f = layered_frame();
    RenderOptions o;
    o.width_px = 1000;
    render_frame(f, dir.file("snap.png"), o);
    const RgbImage img = read_png(dir.file("snap.png"));
    const WorldToPixel t = figure_layout(f, o);

    // expected colour of each row (row 0 kinematic), written out so the palette itself is checked
    const std::uint32_t yellow = 0xf2d16b, red = 0xc8553d, green = 0x6a994e, blue = 0x3d6fb6;
    const std::uint32_t by_row[13] = {0, yellow, yellow, red, red, green, green, red, red, yellow, yellow, blue, blue};
    for (std::size_t i = 0; i < f.x.size(); ++i) {
        const int row = static_cast<int>(f.y[i] / 10.0);
        const std::uint32_t want = row == 0 ? particle_colour(0, 0, f.body[i]) : by_row[row];
        ASSERT_EQ(pixel_at(img, t, f.x[i], f.y[i]), want) << "particle " << i << " row " << row;
    }
    // kinematic particles are grey, the two bodies in two shades
    const std::uint32_t g0 = particle_colour(0, 0, 0), g1 = particle_colour(0, 0, 1);
    EXPECT_NE(g0, g1);
    for (const std::uint32_t g : {g0, g1}) {
        EXPECT_EQ((g >> 16) & 0xff, (g >> 8) & 0xff);
        EXPECT_EQ((g >> 8) & 0xff, g & 0xff);
    }
    // between discs of one row lies the white background; title and scale bar put dark ink in the margins
    EXPECT_EQ(pixel_at(img, t, 10.0, 10.0 * 6 + 10.0), 0xffffffu);  // the corner gap between 4 discs
    int title_ink = 0, bar_ink = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            if (!dark(img.at(x, y))) continue;
            if (y < t.top) ++title_ink;
            if (y > t.py(f.y[0] - 5.0)) ++bar_ink;
        }
    EXPECT_GT(title_ink, 50);
    EXPECT_GT(bar_ink, 50);
}

TEST(Render, GrowthColoursCountFromThePackagesFirstLayer)
{
    // growth layer ids restarting at 0 in each package give the same picture as global ids
    Frame global = layered_frame(), local = layered_frame();
    for (std::size_t i = 0; i < local.x.size(); ++i)
        if (local.package[i] == 1)
            local.layer[i] -= 4;
        else if (local.package[i] == 2)
            local.layer[i] -= 8;
    TempDir dir;
    RenderOptions o;
    o.width_px = 600;
    render_frame(global, dir.file("global.png"), o);
    render_frame(local, dir.file("local.png"), o);
    EXPECT_EQ(read_png(dir.file("global.png")).rgb, read_png(dir.file("local.png")).rgb);
}

TEST(Render, TrueScaleWithoutVerticalExaggeration)
{
    TempDir dir;
    Frame f = layered_frame();
    add_disc(f, 200.0, 200.0, 40.0, 0, 0, -1);  // one big disc above the layers (pregrowth layer 0: yellow)
    RenderOptions o;
    o.width_px = 1200;
    render_frame(f, dir.file("big.png"), o);
    const RgbImage img = read_png(dir.file("big.png"));
    const WorldToPixel t = figure_layout(f, o);

    const int cx = static_cast<int>(std::floor(t.px(200.0))), cy = static_cast<int>(std::floor(t.py(200.0)));
    const std::uint32_t c = img.at(cx, cy);
    int horizontal = 0, vertical = 0;
    for (int x = 0; x < img.width; ++x) horizontal += img.at(x, cy) == c && std::abs(x - cx) < 200;
    for (int y = 0; y < img.height; ++y) vertical += img.at(cx, y) == c && std::abs(y - cy) < 200;
    EXPECT_NEAR(horizontal, vertical, 2);
    EXPECT_NEAR(horizontal, 80.0 * t.scale, 3.0);

    // stretching the positions (not the discs) vertically by 1.5 makes the section taller at the same width
    // and scale: the y extent goes from 0..240 m to 2.5..340 m, +97.5 m (still narrower than its 400 m width)
    Frame tall = f;
    for (double& y : tall.y) y *= 1.5;
    const WorldToPixel tt = figure_layout(tall, o);
    EXPECT_DOUBLE_EQ(tt.scale, t.scale);
    EXPECT_NEAR(tt.height - t.height, 97.5 * t.scale, 1.0);
}

TEST(Render, FixedWindowClipsToThePlotArea)
{
    TempDir dir;
    const Frame f = layered_frame();
    RenderOptions o;
    o.width_px = 600;
    o.x_min = 100, o.x_max = 200, o.y_min = 42, o.y_max = 82;  // discs of row 8 (y 80..90) cross the top edge
    render_frame(f, dir.file("w.png"), o);
    const RgbImage img = read_png(dir.file("w.png"));
    const WorldToPixel t = figure_layout(f, o);
    EXPECT_NEAR(t.plot_width, 100.0 * t.scale, 1e-9);
    EXPECT_NEAR(t.plot_height, 40.0 * t.scale, 1e-9);
    EXPECT_EQ(pixel_at(img, t, 105.0, 81.0), 0xc8553du);  // inside: row 8 = early growth layer 7, red
    EXPECT_EQ(pixel_at(img, t, 105.0, 83.0), 0xffffffu);  // above the window: clipped
    EXPECT_EQ(pixel_at(img, t, 95.0, 65.0), 0xffffffu);   // left of the window: clipped
}

TEST(Render, SvgOnlyWhenAskedAndNoTempFiles)
{
    TempDir dir;
    const Frame f = layered_frame();
    RenderOptions o;
    o.width_px = 500;
    render_frame(f, dir.file("a.png"), o);
    EXPECT_EQ(dir.names(), (std::set<std::string>{"a.png"}));

    o.svg = true;
    o.title = "custom title";
    render_frame(f, dir.file("b.png"), o);
    EXPECT_EQ(dir.names(), (std::set<std::string>{"a.png", "b.png", "b.svg"}));
    EXPECT_EQ(svg_path_for(dir.file("b.png")), dir.file("b.svg"));
    const std::string svg = read_bytes(dir.file("b.svg"));
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("width=\"500"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(Render, BrokenBondsAndBodiesOverlays)
{
    TempDir dir;
    Frame f = layered_frame();
    // along the kinematic row: a broken bond (5, 5)-(105, 5) and an unbroken one (205, 5)-(215, 5)
    f.bond_a = {f.id[0], f.id[20]};
    f.bond_b = {f.id[10], f.id[21]};
    f.bond_broken = {1, 0};
    RenderOptions o;
    o.width_px = 1000;
    const WorldToPixel t = figure_layout(f, o);

    render_frame(f, dir.file("plain.png"), o);
    o.broken_bonds = true;
    render_frame(f, dir.file("bonds.png"), o);
    const RgbImage plain = read_png(dir.file("plain.png")), bonds = read_png(dir.file("bonds.png"));
    EXPECT_EQ(pixel_at(plain, t, 55.0, 5.0), particle_colour(0, 0, 0));
    EXPECT_TRUE(dark(pixel_at(bonds, t, 55.0, 5.0)));                     // on the broken bond's line
    EXPECT_EQ(pixel_at(bonds, t, 215.0, 5.0), particle_colour(0, 0, 1));  // unbroken bonds are not drawn
    EXPECT_EQ(pixel_at(bonds, t, 15.0, 15.0), pixel_at(plain, t, 15.0, 15.0));

    o.broken_bonds = false;
    o.bodies = false;
    render_frame(f, dir.file("nobodies.png"), o);
    const RgbImage nob = read_png(dir.file("nobodies.png"));
    EXPECT_EQ(nob.height, plain.height);  // the window still holds the kinematic particles
    EXPECT_EQ(pixel_at(nob, t, 55.0, 5.0), 0xffffffu);
    EXPECT_EQ(pixel_at(nob, t, 55.0, 15.0), pixel_at(plain, t, 55.0, 15.0));
}

TEST(Render, BadInputThrowsAndLeavesNothing)
{
    TempDir dir;
    const Frame f = layered_frame();
    RenderOptions o;
    EXPECT_THROW(render_frame(Frame{}, dir.file("empty.png"), o), std::invalid_argument);
    EXPECT_THROW(render_frame(f, dir.file("wrong.jpg"), o), std::invalid_argument);
    Frame bad = f;
    bad.layer.pop_back();
    EXPECT_THROW(render_frame(bad, dir.file("bad.png"), o), std::invalid_argument);
    o.width_px = 10;
    EXPECT_THROW(render_frame(f, dir.file("narrow.png"), o), std::invalid_argument);
    o.width_px = 400;
    try {
        render_frame(f, dir.file("missing/sub/x.png"), o);
        FAIL() << "expected a throw";
    } catch (const std::runtime_error& err) {
        EXPECT_NE(std::string(err.what()).find("missing/sub/x.png"), std::string::npos) << err.what();
    }
    EXPECT_TRUE(dir.names().empty());
    EXPECT_THROW(read_png(dir.file("none.png")), std::runtime_error);
}

TEST(Render, RunDirectoryCommand)
{
    TempDir dir;
    RenderCommandOptions o;
    o.width_px = 400;
    o.svg = true;

    o.run_dir = dir.file("absent");
    EXPECT_EQ(render_run_directory(o), ExitStatus::bad_input);
    fs::create_directories(dir.path() / "run" / "snapshots");
    o.run_dir = dir.file("run");
    EXPECT_EQ(render_run_directory(o), ExitStatus::bad_input);  // no snapshots
    EXPECT_FALSE(fs::exists(dir.path() / "run" / "figures"));

    Provenance p;
    p.scene_name = "synthetic";
    Frame f = layered_frame();
    write_snapshot(dir.file("run/snapshots/snap_0000.h5"), f, p);
    for (double& y : f.y) y -= 20.0;  // the second frame reaches lower: the shared window grows
    f.slip = 1500;
    write_snapshot(dir.file("run/snapshots/snap_0001.h5"), f, p);

    ::testing::internal::CaptureStdout();
    const ExitStatus status = render_run_directory(o);
    const std::string printed = ::testing::internal::GetCapturedStdout();
    ASSERT_EQ(status, ExitStatus::done);
    const fs::path figs = dir.path() / "run" / "figures";
    for (const char* name : {"snap_0000.png", "snap_0000.svg", "snap_0001.png", "snap_0001.svg"}) {
        EXPECT_TRUE(fs::exists(figs / name)) << name;
        EXPECT_NE(printed.find((figs / name).string()), std::string::npos) << printed;
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(figs), fs::directory_iterator{}), 4);
    const RgbImage a = read_png((figs / "snap_0000.png").string()), b = read_png((figs / "snap_0001.png").string());
    EXPECT_EQ(a.width, 400);
    EXPECT_EQ(a.height, b.height);  // one window for the whole run

    // --out: the figures go there (created), the run directory's own are left as they were
    const auto before = fs::last_write_time(figs / "snap_0000.png");
    o.out = dir.file("elsewhere/figs");
    o.svg = false;
    ::testing::internal::CaptureStdout();
    ASSERT_EQ(render_run_directory(o), ExitStatus::done);
    ::testing::internal::GetCapturedStdout();
    EXPECT_TRUE(fs::exists(dir.path() / "elsewhere/figs/snap_0000.png"));
    EXPECT_TRUE(fs::exists(dir.path() / "elsewhere/figs/snap_0001.png"));
    EXPECT_EQ(fs::last_write_time(figs / "snap_0000.png"), before);
}

TEST(Render, TitleNamesTheSceneAndTheSlipOnce)
{
    Frame f = layered_frame();  // label "synthetic", slip 750 m
    EXPECT_EQ(figure_title("flexural_slip (paper)", f), "flexural_slip (paper): slip 750 m");
    f.label = "slip 750 m";  // a fault-fold snapshot's own label: not repeated
    EXPECT_EQ(figure_title("", f), "slip 750 m");
    f.slip = 0;
    f.label = "settled";
    EXPECT_EQ(figure_title("column", f), "column: settled, t = 12.5 s");
}

namespace {
//! How many pixels of the band under the section (right half, where the legend is) have this colour.
int legend_pixels(const RgbImage& img, const WorldToPixel& t, std::uint32_t colour)
{
    int n = 0;
    for (int y = static_cast<int>(t.top + t.plot_height) + 1; y < img.height; ++y)
        for (int x = img.width / 2; x < img.width; ++x) n += img.at(x, y) == colour;
    return n;
}
}  // namespace

TEST(Render, LegendShowsThePackagesPresentAndTheBasement)
{
    TempDir dir;
    Frame f = layered_frame();
    RenderOptions o;
    o.width_px = 1000;
    render_frame(f, dir.file("all.png"), o);
    const WorldToPixel t = figure_layout(f, o);
    const RgbImage all = read_png(dir.file("all.png"));
    const std::uint32_t green = particle_colour(1, 0, -1), blue = particle_colour(2, 2, -1);
    const std::uint32_t grey = particle_colour(0, 0, 0);
    EXPECT_GT(legend_pixels(all, t, green), 20);  // early growth's swatch
    EXPECT_GT(legend_pixels(all, t, blue), 20);   // late growth's
    EXPECT_GT(legend_pixels(all, t, grey), 20);   // the basement's

    // no late growth in the frame: no late-growth swatch; no legend: none at all
    Frame early = f;
    for (auto& p : early.package) p = std::min(p, 1);
    render_frame(early, dir.file("early.png"), o);
    EXPECT_EQ(legend_pixels(read_png(dir.file("early.png")), t, blue), 0);
    o.legend = false;
    render_frame(f, dir.file("none.png"), o);
    const RgbImage none = read_png(dir.file("none.png"));
    EXPECT_EQ(legend_pixels(none, t, green), 0);
    EXPECT_EQ(legend_pixels(none, t, grey), 0);
}
