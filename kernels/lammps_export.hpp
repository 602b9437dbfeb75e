#pragma once
//! \file lammps_export.hpp  A particle state as a LAMMPS data file, plus a file of LAMMPS variables that
//! describes the scene, for the side-by-side runs of bench/lammps/in.pack (repulsion, frictional, bonded).
//!
//! The data file is 2D, `units si`, `atom_style sphere` (columns: id type diameter density x y z), with a
//! Velocities section. Atom ids are the state's ids + 1 (LAMMPS ids start at 1). Atom types number the
//! distinct masses (1 = lightest), because LAMMPS's mass-proportional drag (fix viscous ... scale) is per type.
//!
//! With bonds, `atom_style hybrid sphere bond` (columns: id type x y z diameter density molecule) and a Bonds
//! section. A stratadem bond is kn (R - r) at every r (R = r_a + r_b), while the contact of the same pair,
//! kn (R - r) for r < R, still acts in LAMMPS: the 2021 LAMMPS of Debian keeps bonded pairs in its granular
//! neighbour lists whatever special_bonds says. So the LAMMPS bond is tension only, kn (R - r) for r > R and 0
//! below, as a `bond_style table linear 3` with one table per distinct R (bond type): nodes at R/2, R and
//! 3R/2, which the table's spline and linear interpolation reproduce exactly. The tables go to
//! `path + ".bond_table"`; LAMMPS bonds do not break.
//!
//! Masses: stratadem's disc of radius r has m = density pi r^2 (1 m thick). LAMMPS 2022's read_data
//! computes a sphere's mass as density * 4 pi / 3 * r^3 even in 2D, so the exporter writes for each disc the
//! density rho' that makes LAMMPS's product equal the state's mass exactly (to the bit).
#include "kernels/state.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

//! The bench box and contact model as LAMMPS sees them (SI units).
struct LammpsScene {
    double width = 0;    //!< walls at x = 0, x = width (sides) and y = 0 (base), m
    double top = 0;      //!< the LAMMPS box reaches this high (above every disc), m
    double dt = 0;       //!< s
    double kn = 0;       //!< normal stiffness of contacts and walls, N/m
    double ks = 0;       //!< tangential stiffness (0: frictionless), N/m
    double mu = 0;       //!< Coulomb coefficient
    double gy = -9.81;   //!< gravity along y, m/s^2 (gx = 0)
    double damping = 0;  //!< mass-proportional drag alpha, 1/s
    double skin = 0;     //!< neighbour skin, m
    //! intact bonds by permanent particle id (state ids); rest length = sum of the two radii. None: no bonds.
    std::vector<std::pair<std::int64_t, std::int64_t>> bonds;
};

//! The density LAMMPS must read so that its mass density * 4 pi / 3 * r^3 (evaluated as LAMMPS does)
//! equals `mass` exactly.
double lammps_sphere_density(double mass, double radius);

//! Writes the free particles of h as a LAMMPS data file at `path` (and, with bonds, their tables at
//! `path + ".bond_table"`). Throws std::invalid_argument when a particle is driven by a body (LAMMPS would
//! need a rigid fix), there are more than 32 distinct masses, a bond names an id not in h, or, with bonds,
//! `path` has white space (LAMMPS reads the table's path as one word); std::runtime_error when a file
//! cannot be written.
void write_lammps_data(const std::string& path, const HostState& h, const LammpsScene& scene);

//! Writes the scene's LAMMPS variables to `path`, for `include` by bench/lammps/in.pack: model (bonded with
//! bonds, else frictional when ks or mu > 0, else repulsion), data_file, dt, kn, ks, mu, g, g_dir, width,
//! skin, damping, viscous_scale (the per-type drag scale) and comm_cutoff (m: beyond the longest bond a
//! table allows, so that a rank sees both discs of its bonds). Throws std::invalid_argument for bonds with
//! friction (in.pack has no such model).
void write_lammps_settings(const std::string& path, const std::string& data_path, const HostState& h,
                           const LammpsScene& scene);

}  // namespace stratadem
