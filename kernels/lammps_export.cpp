//! \file lammps_export.cpp  Writing a state for LAMMPS (see lammps_export.hpp).
#include "kernels/lammps_export.hpp"

#include "core/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace stratadem {
namespace {

constexpr int kMaxTypes = 32;

//! %.17g: every double written this way reads back to the same bits.
std::string num(double v)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

//! Atom type (1, 2, ...) of each distinct mass, lightest first.
std::map<double, int> types_by_mass(const HostState& h)
{
    std::map<double, int> types;
    for (int i = 0; i < h.n; ++i) {
        if (h.body(i) >= 0)
            throw std::invalid_argument("LAMMPS export: particle " + std::to_string(h.id(i)) +
                                        " is driven by a body; only free particles can be exported");
        types.emplace(h.mass(i), 0);
    }
    if (types.size() > kMaxTypes)
        throw std::invalid_argument("LAMMPS export: " + std::to_string(types.size()) + " distinct masses; at most " +
                                    std::to_string(kMaxTypes) + " (one LAMMPS atom type each, for the per-type drag)");
    int t = 0;
    for (auto& e : types) e.second = ++t;
    return types;
}

}  // namespace

double lammps_sphere_density(double mass, double radius)
{
    // LAMMPS (AtomVecSphere::data_atom_post): rmass = density * (4.0 * MY_PI / 3.0 * r * r * r), evaluated
    // left to right. Start from the quotient and step by one ulp until the product is exact.
    const double volume = 4.0 * M_PI / 3.0 * radius * radius * radius;
    double rho = mass / volume;
    for (int k = 0; k < 8 && rho * volume != mass; ++k) rho = std::nextafter(rho, rho * volume < mass ? INFINITY : 0.0);
    return rho;
}

void write_lammps_data(const std::string& path, const HostState& h, const LammpsScene& scene)
{
    const auto types = types_by_mass(h);
    // The box only has to hold the discs: the walls are fixes at x = 0, x = width and y = 0.
    double rmax = 0;
    for (int i = 0; i < h.n; ++i) rmax = std::max(rmax, h.radius(i));
    const double margin = 2 * rmax;
    std::string s = "stratadem state for LAMMPS (2D, units si, atom_style sphere)\n\n";
    s += std::to_string(h.n) + " atoms\n" + std::to_string(types.size()) + " atom types\n\n";
    s += num(-margin) + " " + num(scene.width + margin) + " xlo xhi\n";
    s += num(-margin) + " " + num(scene.top + margin) + " ylo yhi\n";
    s += "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    for (int i = 0; i < h.n; ++i)
        s += std::to_string(h.id(i) + 1) + " " + std::to_string(types.at(h.mass(i))) + " " + num(2 * h.radius(i)) +
             " " + num(lammps_sphere_density(h.mass(i), h.radius(i))) + " " + num(h.x(i, 0)) + " " + num(h.x(i, 1)) +
             " 0\n";
    s += "\nVelocities\n\n";
    for (int i = 0; i < h.n; ++i)
        s += std::to_string(h.id(i) + 1) + " " + num(h.v(i, 0)) + " " + num(h.v(i, 1)) + " 0 0 0 0\n";
    write_file_atomically(path, s);
}

void write_lammps_settings(const std::string& path, const std::string& data_path, const HostState& h,
                           const LammpsScene& scene)
{
    const auto types = types_by_mass(h);
    // fix viscous applies F = -gamma_t v with gamma_t = damping * scale_t: scale_t = the type's mass makes it
    // stratadem's drag -alpha m v.
    std::string scale;
    for (const auto& [mass, t] : types)
        scale += (scale.empty() ? "" : " ") + ("scale " + std::to_string(t) + " " + num(mass));
    std::string s = "# LAMMPS variables of a stratadem scene (kernels/lammps_export.hpp); include before read_data\n";
    // in.pack's pair style: gran/hooke without friction, gran/hooke/history with it
    s += std::string("variable model string ") + (scene.ks > 0 || scene.mu > 0 ? "frictional" : "repulsion") + "\n";
    s += "variable data_file string \"" + data_path + "\"\n";
    s += "variable dt equal " + num(scene.dt) + "\n";
    s += "variable kn equal " + num(scene.kn) + "\n";
    s += "variable ks equal " + num(scene.ks) + "\n";
    s += "variable mu equal " + num(scene.mu) + "\n";
    s += "variable g equal " + num(std::fabs(scene.gy)) + "\n";
    s += "variable g_dir equal " + num(scene.gy < 0 ? -1.0 : 1.0) + "\n";
    s += "variable width equal " + num(scene.width) + "\n";
    s += "variable skin equal " + num(scene.skin) + "\n";
    s += "variable damping equal " + num(scene.damping) + "\n";
    s += "variable viscous_scale string \"" + scale + "\"\n";
    write_file_atomically(path, s);
}

}  // namespace stratadem
