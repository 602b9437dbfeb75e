#include "experiments/rocklab/repose.hpp"

#include "core/spec/config_error.hpp"
#include "core/geometry/deposition.hpp"
#include "experiments/rocklab/report.hpp"
#include "experiments/rocklab/sample.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stratadem {

namespace {

//! The column of the material without its bonds and cohesion, deposited between x = 0 and `width` on a
//! kinematic floor row (body 0, at rest) of `floor_length`, beside a wall at x = 0; its dt chosen.
Scene repose_scene(SceneSpec spec, const LabGeometry& g, double width, double height, double floor_length,
                   std::size_t& columns_elements)
{
    const int mat = material_index(spec, spec.lab.material, "lab.material");
    spec.materials[mat].bond = BondRule::none;  // the pile is the material without its bonds and
    spec.materials[mat].c0 = 0.0;               // cohesion: what is left is its residual friction
    const std::vector<Disc> floor = floor_row(floor_length, g.rmin);
    DepositionLimits lim;
    lim.x_left = 0;
    lim.x_right = width;
    lim.sea_level = height;
    Random rng(spec.seed);
    const RadiusDraw draw(g.rmin, g.rmax, spec.lab.radius_classes);
    std::vector<Disc> all = deposit(floor, lim, draw.sizes(), [&] { return draw.next(rng); });
    columns_elements = all.size();
    all.insert(all.end(), floor.begin(), floor.end());
    std::vector<double> density;
    for (const auto& m : spec.materials) density.push_back(m.density);
    HostState h = make_particles(all, density, std::vector<int>(all.size(), mat));
    for (std::size_t i = columns_elements; i < all.size(); ++i) h.body(i) = 0;

    const std::vector<PairRule> rules = lab_pair_rules(spec);
    const double kn = spec.materials[mat].kn;
    std::vector<WallSegment> walls{{0.0, -2 * g.rmax, 0.0, 3 * height, kn, -1}};
    Scene scene;
    scene.spec = spec;
    scene.engine = std::make_unique<Engine>(engine_params(spec), h, rules, static_cast<int>(spec.materials.size()),
                                            walls, std::vector<Body>(1));
    choose_time_step(scene, "repose");
    return scene;
}

//! Runs the collapse until every element is slower than lab.repose_max_speed (after 10 s at least) or
//! lab.repose_time; sets at_rest, final_max_speed and settle_time.
void collapse(Scene& scene, const LabProgress& progress, ReposeResult& res)
{
    Engine& e = *scene.engine;
    const LabSpec& lab = scene.spec.lab;
    const long chunk = std::max(1L, static_cast<long>(std::lround(1.0 / scene.dt)));  // about 1 s
    const double t0 = e.time();
    while (e.time() - t0 < lab.repose_time) {
        e.run(chunk);
        res.final_max_speed = fastest_particle(e.state()).speed;
        // at rest: every element slow, and not merely at the turning point of the first collapse
        if (e.time() - t0 > 10.0 && res.final_max_speed < lab.repose_max_speed) {
            res.at_rest = true;
            break;
        }
        if (progress && static_cast<long>(e.time() - t0) % 50 == 0) {
            char line[120];
            std::snprintf(line, sizeof line, "  repose: t = %.0f s, max speed %.3g m/s", e.time() - t0,
                          res.final_max_speed);
            progress(line);
        }
    }
    res.settle_time = e.time() - t0;
}

//! The surface of the pile: the highest disc top in each column 2 r_max wide; its height and run-out.
void pile_surface(const HostState& s, double rmax, double floor_length, ReposeResult& res)
{
    const double col = 2 * rmax;
    std::vector<double> top(static_cast<std::size_t>(floor_length / col) + 1, -1e300);
    for (int i = 0; i < s.n; ++i) {
        if (s.body(i) >= 0) continue;
        const int c = static_cast<int>(s.x(i, 0) / col);
        if (c < 0 || c >= static_cast<int>(top.size())) continue;
        top[c] = std::max(top[c], s.x(i, 1) + s.radius(i));
        res.runout = std::max(res.runout, s.x(i, 0) + s.radius(i));
    }
    for (std::size_t c = 0; c < top.size(); ++c)
        if (top[c] > -1e299) {
            res.surface_x.push_back((c + 0.5) * col);
            res.surface_y.push_back(top[c]);
            res.pile_height = std::max(res.pile_height, top[c]);
        }
}

//! The angle of repose: a line fitted between the crest and the toe (the outermost columns above 80% and
//! below 20% of the pile's height), and its r^2.
void fit_repose_angle(ReposeResult& res)
{
    std::size_t first = 0, last = res.surface_x.size();
    for (std::size_t k = 0; k < res.surface_x.size(); ++k)
        if (res.surface_y[k] >= 0.8 * res.pile_height) first = k;
    for (std::size_t k = res.surface_x.size(); k-- > first;)
        if (res.surface_y[k] <= 0.2 * res.pile_height) last = k;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (std::size_t k = first; k <= last && k < res.surface_x.size(); ++k) {
        const double x = res.surface_x[k], y = res.surface_y[k];
        n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
    }
    res.fit_points = static_cast<int>(n);
    const double den = n * sxx - sx * sx;
    if (n >= 3 && den > 0) {
        const double slope = (n * sxy - sx * sy) / den;
        res.angle_deg = std::atan(std::abs(slope)) * 180.0 / 3.14159265358979323846;
        const double vy = n * syy - sy * sy;
        res.fit_r2 = vy > 0 ? (n * sxy - sx * sy) * (n * sxy - sx * sy) / (den * vy) : 1.0;
    }
}

}  // namespace

ReposeResult lab_repose(const SceneSpec& spec, const LabProgress& progress)
{
    if (!(std::hypot(spec.gravity.x, spec.gravity.y) > 0))
        throw ConfigError(spec.source_file, "scene.gravity", "[0, 0]", "a non-zero gravity for the repose test");
    const LabGeometry g = lab_geometry(spec);
    const double width = spec.lab.repose_width_diameters * 2 * g.mean_radius;
    const double height = spec.lab.repose_aspect * width;
    const double floor_length = width + 6 * height + 4 * g.rmax;  // room for the run-out
    std::size_t ncol = 0;
    Scene scene = repose_scene(spec, g, width, height, floor_length, ncol);

    ReposeResult res;
    res.elements = static_cast<int>(ncol);
    if (progress) {
        char line[160];
        std::snprintf(line, sizeof line, "repose: column %.0f x %.0f m, %zu elements, dt %.3g s", width, height, ncol,
                      scene.dt);
        progress(line);
    }
    collapse(scene, progress, res);
    pile_surface(to_host(scene.engine->state()), g.rmax, floor_length, res);
    fit_repose_angle(res);
    return res;
}

nlohmann::json repose_json(const SceneSpec& spec, const LabProgress& progress)
{
    const ReposeResult r = lab_repose(spec, progress);
    if (progress) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "repose: angle %.2f deg (R^2 %.3f, %d columns), height %.0f m, run-out %.0f m, %s", r.angle_deg,
                      r.fit_r2, r.fit_points, r.pile_height, r.runout,
                      r.at_rest ? "at rest" : "NOT at rest by lab.repose_time");
        progress(line);
    }
    const int mat = material_index(spec, spec.lab.material, "lab.material");
    return {{"format", "stratadem-lab-1"},
            {"test", "repose"},
            {"scene", spec.name},
            {"material", material_json(spec.materials[mat])},
            {"resolution", to_string(spec.lab.resolution)},
            {"seed", spec.seed},
            {"angle_of_repose_deg", r.angle_deg},
            {"fit_r2", r.fit_r2},
            {"fit_points", r.fit_points},
            {"pile_height_m", r.pile_height},
            {"runout_m", r.runout},
            {"settle_time_s", r.settle_time},
            {"final_max_speed_m_per_s", r.final_max_speed},
            {"at_rest", r.at_rest},
            {"elements", r.elements},
            {"surface_x_m", r.surface_x},
            {"surface_y_m", r.surface_y}};
}

}  // namespace stratadem
