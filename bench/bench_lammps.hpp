#pragma once
//! \file bench_lammps.hpp  The bench's side of the comparison with LAMMPS (docs/performance.md, "Side by side
//! with LAMMPS"; scripts/bench-vs-lammps; bench/lammps/in.pack).
#include <string>

namespace stratadem::bench {

//! --stratadem_lammps_data=<model>/<N>:PATH: writes the settled pack of the case (at rest) as a LAMMPS data
//! file at PATH and the case's LAMMPS variables (dt, kn, ks, mu, box, skin, drag) at PATH.in, for
//! `lmp -in bench/lammps/in.pack -var scene PATH.in`. Bonded: the engine's intact bonds after bonding (LAMMPS's
//! never break), with their tables at PATH.bond_table (kernels/lammps_export.hpp).
void write_lammps_case(const std::string& case_and_path);

//! --stratadem_run=<model>/<N> --steps=S: the whole-process side of the comparison. Builds the case's
//! engine on its pack at rest (no warm-up, as LAMMPS) and runs S steps; prints one line
//! `stratadem_run case=... steps=S loop_s=... ke=... xsum=... ysum=... bonds_intact=...` (kinetic energy of
//! translation, J, and the sums of the disc centres, m: the same as bench/lammps/in.pack's thermo line; the
//! intact bonds at the end, 0 without bonds).
void run_case(const std::string& case_name, long steps);

}  // namespace stratadem::bench
