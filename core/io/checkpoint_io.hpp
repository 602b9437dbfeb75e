#pragma once
//! \file checkpoint_io.hpp  Restart checkpoints: a flat set of named arrays and texts, written to one
//! HDF5 file atomically, with a checksum so that a truncated or damaged file is refused on reading.
//!
//! Layout ("stratadem-checkpoint-1"):
//!   root attributes  format, the provenance of snapshots (snapshot_io.hpp), checksum (uint64: FNV-1a 64
//!                    over every entry's name, length and bytes, in index order), complete (int32 = 1,
//!                    written last)
//!   /index.f64, /index.i32, /index.i64, /index.text   the entry names of each kind (strings)
//!   /<name>          one dataset per entry: float64, int32, int64, or a 1-element string
//! The names are the writer's (e.g. "engine.x", "run.next_snapshot"); a reader asks for the ones it
//! knows by name and gets an error naming the file and entry when one is missing.
#include "core/io/provenance.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace stratadem {

inline constexpr const char* checkpoint_format = "stratadem-checkpoint-1";

//! Host-side content of a checkpoint. Scalars are 1-element arrays (put/get do that for you).
struct Checkpoint {
    std::string source;  //!< the file it was read from (for messages); empty when built in memory
    std::map<std::string, std::vector<double>> f64;
    std::map<std::string, std::vector<int>> i32;
    std::map<std::string, std::vector<std::int64_t>> i64;
    std::map<std::string, std::string> text;

    void put(const std::string& k, double v) { f64[k] = {v}; }
    void put(const std::string& k, int v) { i32[k] = {v}; }
    void put(const std::string& k, std::int64_t v) { i64[k] = {v}; }
    void put(const std::string& k, bool v) { i32[k] = {v ? 1 : 0}; }
    void put(const std::string& k, const std::string& v) { text[k] = v; }
    void put(const std::string& k, const char* v) { text[k] = v; }

    //! The array or scalar named k; std::runtime_error naming the file and entry if missing (or, for a
    //! scalar, not of length 1).
    const std::vector<double>& f64s(const std::string& k) const;
    const std::vector<int>& i32s(const std::string& k) const;
    const std::vector<std::int64_t>& i64s(const std::string& k) const;
    double real(const std::string& k) const;
    int int32(const std::string& k) const;
    std::int64_t int64(const std::string& k) const;
    bool flag(const std::string& k) const { return int32(k) != 0; }
    const std::string& str(const std::string& k) const;
    bool has(const std::string& k) const;
};

//! FNV-1a 64 of the whole content (what the `checksum` attribute holds).
std::uint64_t checkpoint_checksum(const Checkpoint& c);

//! Writes `c` to `path` through a temp file, fsync and rename (core/io/atomic_file.hpp): `path` is the old
//! file or the complete new one. Throws std::runtime_error naming the path.
void write_checkpoint(const std::string& path, const Checkpoint& c, const Provenance& prov);

//! Reads and verifies a checkpoint: a missing, truncated, non-HDF5 or foreign file, a missing
//! `complete` mark, a missing entry or a checksum mismatch throw std::runtime_error naming the path
//! and what is wrong. `prov`, when given, receives the stored provenance.
Checkpoint read_checkpoint(const std::string& path, Provenance* prov = nullptr);

}  // namespace stratadem
