//! \file lammps_export.cpp  Writing a state for LAMMPS (see lammps_export.hpp).
#include "kernels/lammps_export.hpp"

#include "core/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>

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

//! The largest disc radius of h, m.
double largest_radius(const HostState& h)
{
    double rmax = 0;
    for (int i = 0; i < h.n; ++i) rmax = std::max(rmax, h.radius(i));
    return rmax;
}

//! Index in h of every permanent id.
std::unordered_map<std::int64_t, int> index_of_ids(const HostState& h)
{
    std::unordered_map<std::int64_t, int> index;
    for (int i = 0; i < h.n; ++i) index.emplace(h.id(i), i);
    return index;
}

//! Rest length R = r_a + r_b of each bond (as the pair kernel sums it), in the scene's order.
std::vector<double> bond_rest_lengths(const HostState& h, const LammpsScene& scene)
{
    std::vector<double> rest;
    if (scene.bonds.empty()) return rest;
    const auto index = index_of_ids(h);
    rest.reserve(scene.bonds.size());
    for (const auto& [a, b] : scene.bonds) {
        const auto ia = index.find(a), ib = index.find(b);
        if (ia == index.end() || ib == index.end())
            throw std::invalid_argument("LAMMPS export: bond " + std::to_string(a) + "-" + std::to_string(b) +
                                        " names a particle id that is not in the state");
        rest.push_back(h.radius(ia->second) + h.radius(ib->second));
    }
    return rest;
}

//! Bond type (1, 2, ...) of each distinct rest length, shortest first.
std::map<double, int> bond_types_by_rest_length(const std::vector<double>& rest)
{
    std::map<double, int> types;
    for (double R : rest) types.emplace(R, 0);
    int t = 0;
    for (auto& e : types) e.second = ++t;
    return types;
}

//! One table of bond_style table per rest length R: the tension-only spring kn (R - r) for r > R, 0 for
//! r <= R (the contact of the pair gives kn (R - r) below R), nodes at R/2, R, 3R/2 computed as LAMMPS
//! spaces them (lo + i (hi - lo) / 2), so that its spline passes through them and its linear lookup is exact.
std::string bond_tables(const std::map<double, int>& types, double kn)
{
    std::string s = "# stratadem bonds as tension-only springs (kernels/lammps_export.hpp), units si\n";
    for (const auto& [R, t] : types) {
        const double lo = 0.5 * R, hi = 1.5 * R, delta = (hi - lo) / 2;
        s += "\nB" + std::to_string(t) + "\nN 3 EQ " + num(R) + "\n\n";
        for (int k = 0; k < 3; ++k) {
            const double r = k == 2 ? hi : lo + k * delta;
            const double stretch = r > R ? r - R : 0.0;
            s += std::to_string(k + 1) + " " + num(r) + " " + num(0.5 * kn * stretch * stretch) + " " +
                 num(stretch > 0 ? -kn * stretch : 0.0) + "\n";
        }
    }
    return s;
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
    const bool bonded = !scene.bonds.empty();
    const std::vector<double> rest = bond_rest_lengths(h, scene);
    const auto bond_types = bond_types_by_rest_length(rest);
    const std::string table_path = path + ".bond_table";
    if (bonded && table_path.find_first_of(" \t\n") != std::string::npos)
        throw std::invalid_argument("LAMMPS export: the path '" + path +
                                    "' has white space; LAMMPS reads a bond table's path as one word");
    // The box only has to hold the discs: the walls are fixes at x = 0, x = width and y = 0.
    const double margin = 2 * largest_radius(h);
    std::string s = std::string("stratadem state for LAMMPS (2D, units si, atom_style ") +
                    (bonded ? "hybrid sphere bond" : "sphere") + ")\n\n";
    s += std::to_string(h.n) + " atoms\n" + std::to_string(types.size()) + " atom types\n";
    if (bonded)
        s += std::to_string(scene.bonds.size()) + " bonds\n" + std::to_string(bond_types.size()) + " bond types\n";
    s += "\n" + num(-margin) + " " + num(scene.width + margin) + " xlo xhi\n";
    s += num(-margin) + " " + num(scene.top + margin) + " ylo yhi\n";
    s += "-0.5 0.5 zlo zhi\n\n";
    if (bonded) {
        s += "Bond Coeffs # table\n\n";
        for (const auto& [R, t] : bond_types)
            s += std::to_string(t) + " " + table_path + " B" + std::to_string(t) + "\n";
        s += "\nAtoms # hybrid\n\n";
    } else {
        s += "Atoms # sphere\n\n";
    }
    for (int i = 0; i < h.n; ++i) {
        const std::string id = std::to_string(h.id(i) + 1), type = std::to_string(types.at(h.mass(i)));
        const std::string diameter = num(2 * h.radius(i)), density = num(lammps_sphere_density(h.mass(i), h.radius(i)));
        const std::string xy = num(h.x(i, 0)) + " " + num(h.x(i, 1)) + " 0";
        // hybrid: x y z, then the sphere columns, then the bond style's molecule id
        s += bonded ? id + " " + type + " " + xy + " " + diameter + " " + density + " 1\n"
                    : id + " " + type + " " + diameter + " " + density + " " + xy + "\n";
    }
    s += "\nVelocities\n\n";
    for (int i = 0; i < h.n; ++i)
        s += std::to_string(h.id(i) + 1) + " " + num(h.v(i, 0)) + " " + num(h.v(i, 1)) + " 0 0 0 0\n";
    if (bonded) {
        s += "\nBonds\n\n";
        for (std::size_t k = 0; k < scene.bonds.size(); ++k)
            s += std::to_string(k + 1) + " " + std::to_string(bond_types.at(rest[k])) + " " +
                 std::to_string(scene.bonds[k].first + 1) + " " + std::to_string(scene.bonds[k].second + 1) + "\n";
        write_file_atomically(table_path, bond_tables(bond_types, scene.kn));
    }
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
    const bool friction = scene.ks > 0 || scene.mu > 0;
    if (!scene.bonds.empty() && friction)
        throw std::invalid_argument("LAMMPS export: bonds with friction (ks " + num(scene.ks) + " N/m, mu " +
                                    num(scene.mu) + "): bench/lammps/in.pack's bonded model is frictionless");
    const char* model = !scene.bonds.empty() ? "bonded" : friction ? "frictional" : "repulsion";
    s += std::string("variable model string ") + model + "\n";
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
    // a bond table reaches 3R/2 <= 3 r_max: a rank must see that far beyond its domain, plus the skin
    s += "variable comm_cutoff equal " + num(3 * largest_radius(h) + scene.skin) + "\n";
    write_file_atomically(path, s);
}

}  // namespace stratadem
