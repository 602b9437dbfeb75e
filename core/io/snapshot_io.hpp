#pragma once
//! \file snapshot_io.hpp  HDF5 snapshots (one file per snapshot, written atomically) and an XDMF index.
//!
//! Layout of a snapshot file ("stratadem-snapshot-1"), N particles, B bonds, M materials:
//!   root attributes  format = "stratadem-snapshot-1", git_revision, kokkos_version, kokkos_backend,
//!                    threads (int32), seed (uint64), scene, command_line, created_utc, resolved_config,
//!                    step (int64), time (float64, s), slip (float64, m), label   (strings: variable length, UTF-8)
//!   /particles/position  N x 3 float64, m (z = 0)     /particles/velocity N x 3 float64, m/s (z = 0)
//!   /particles/radius    N float64, m                 /particles/material, layer, package, body  N int32
//!   /particles/id        N int64                      /particles/vertex  N int64 = 0..N-1 (XDMF connectivity)
//!   /bonds/a, /bonds/b   B int64 (particle ids)       /bonds/broken  B uint8 (0/1)
//!   /materials/names     M variable-length strings (index = material id)
//! Numeric datasets of >= 1024 rows are chunked and shuffle+deflate(1) compressed (lossless: doubles round-trip
//! bit-exactly); smaller ones are contiguous.
//! The HDF5 library used here is not thread-safe in general: call these from one thread at a time.
#include "core/io/provenance.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

//! Value of the root attribute `format` of every snapshot this version writes and reads.
inline constexpr const char* snapshot_format = "stratadem-snapshot-1";

//! Host-side copy of the state at one instant. All per-particle vectors have the same length N,
//! all per-bond vectors the same length B.
struct Frame {
    std::int64_t step = 0;                                        //!< time step index
    double time = 0.0;                                            //!< simulated time, s
    double slip = 0.0;                                            //!< fault slip, m (0 if there is no fault)
    std::string label;                                            //!< free text, e.g. "end of early growth"
    double sea_level = std::numeric_limits<double>::quiet_NaN();  //!< m (fault-fold runs; NaN: none)
    std::vector<double> x, y, vx, vy, radius;                     //!< m, m, m/s, m/s, m
    std::vector<int> material;                                    //!< material index into material_names
    std::vector<int> layer;                                       //!< layer id
    std::vector<int> package;                                     //!< growth package: 0 pregrowth, 1 early, 2 late
    std::vector<int> body;                                        //!< -1 free, else kinematic body index
    std::vector<std::int64_t> id;                                 //!< stable particle id
    std::vector<std::int64_t> bond_a, bond_b;                     //!< bonded particle ids
    std::vector<std::uint8_t> bond_broken;                        //!< 1 if the bond has broken
    std::vector<std::string> material_names;                      //!< name of each material index
};

//! Writes `frame` and `prov` to the HDF5 file `path` via a temp file and an atomic rename, so that `path`
//! is either the previous file or the complete new one. Throws std::runtime_error naming the path and the
//! problem (inconsistent vector lengths, HDF5 or file system failure).
void write_snapshot(const std::string& path, const Frame& frame, const Provenance& prov);

//! Reads a snapshot written by write_snapshot(). A missing, truncated, non-HDF5 or non-stratadem file,
//! a missing dataset or inconsistent lengths throw std::runtime_error naming the path and what is wrong.
Frame read_snapshot(const std::string& path);

//! Reads only the provenance attributes of a snapshot (same errors as read_snapshot()).
Provenance read_provenance(const std::string& path);

//! What the XDMF index needs of one snapshot or light frame file.
struct XdmfEntry {
    std::string file;            //!< the file's name relative to the directory of the XDMF file
    double time = 0, slip = 0;   //!< s of model time, m of slip
    std::int64_t particles = 0;  //!< N
    std::int64_t bonds = 0;      //!< M
};

//! The XdmfEntry of the snapshot `path` (read from its attributes and dataset sizes only), named `file`.
XdmfEntry xdmf_entry_of(const std::string& path, const std::string& file);

//! Writes (atomically) an XDMF 3 file for ParaView: a temporal collection over `entries`, whose time is
//! the slip (m) when `slip_as_time`, else the model time (s). Each time step is a spatial collection of
//! two Uniform grids: "particles" (Polyvertex topology, XYZ geometry from /particles/position, node
//! attributes id, radius, material, layer, package, body and velocity, and grid attributes slip and time)
//! and "bonds" (Polyline cells of two nodes from /bonds/vertex over the same geometry, cell attribute
//! broken; left out when M = 0). Throws std::runtime_error for a bad entry or when it cannot be written.
void write_xdmf(const std::string& xdmf_path, const std::vector<XdmfEntry>& entries, bool slip_as_time);

}  // namespace stratadem
