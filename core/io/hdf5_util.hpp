#pragma once
//! \file hdf5_util.hpp  Small RAII and typed helpers over the HDF5 C API, shared by the snapshot and
//! checkpoint files (core-internal: only core/*.cpp include it). Every helper takes `where`, the
//! already formatted name of the file for messages (e.g. "snapshot 'run/snap_0001.h5'"), and throws
//! std::runtime_error("<where>: <what> (HDF5: <innermost reason>)") on failure.
#include "core/io/provenance.hpp"

#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace stratadem::h5 {

//! Turns HDF5's automatic error-stack printing off for its lifetime and restores it afterwards.
class QuietHdf5 {
public:
    QuietHdf5();
    ~QuietHdf5();
    QuietHdf5(const QuietHdf5&) = delete;
    QuietHdf5& operator=(const QuietHdf5&) = delete;

private:
    H5E_auto2_t func_ = nullptr;
    void* data_ = nullptr;
};

[[noreturn]] void fail(const std::string& where, const std::string& what);
//! Like fail(), with HDF5's own reason appended when there is one.
[[noreturn]] void fail_hdf5(const std::string& where, const std::string& what);
void check(herr_t rc, const std::string& where, const std::string& what);

//! Owns one HDF5 identifier and closes it with the matching H5?close function.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer, const std::string& where, const std::string& what);
    Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle& operator=(Handle&&) = delete;
    ~Handle() { close(); }
    operator hid_t() const { return id_; }
    //! Closes now and returns the close status (for files, where closing flushes).
    herr_t close();

private:
    hid_t id_;
    Closer closer_;
};

//! Removes a temp file unless released (the write finished and was committed).
class TempFileGuard {
public:
    explicit TempFileGuard(std::string path) : path_(std::move(path)) {}
    ~TempFileGuard();
    void release() { path_.clear(); }

private:
    std::string path_;
};

template <class T> struct Traits;
template <> struct Traits<double> {
    static hid_t mem() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
    static constexpr H5T_class_t cls = H5T_FLOAT;
};
static_assert(sizeof(int) == 4, "int datasets are stored as int32");
template <> struct Traits<int> {
    static hid_t mem() { return H5T_NATIVE_INT; }
    static hid_t file() { return H5T_STD_I32LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct Traits<std::int64_t> {
    static hid_t mem() { return H5T_NATIVE_INT64; }
    static hid_t file() { return H5T_STD_I64LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct Traits<std::uint64_t> {
    static hid_t mem() { return H5T_NATIVE_UINT64; }
    static hid_t file() { return H5T_STD_U64LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct Traits<std::uint8_t> {
    static hid_t mem() { return H5T_NATIVE_UINT8; }
    static hid_t file() { return H5T_STD_U8LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};

// ---- writing -------------------------------------------------------------------------------------

//! Creates `temp` (truncating) for writing.
Handle create_file(const std::string& temp, const std::string& where);
Handle create_group(hid_t loc, const char* name, const std::string& where);

void write_attribute(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* value,
                     const std::string& where);
template <class T> void write_attribute(hid_t loc, const char* name, T value, const std::string& where)
{
    write_attribute(loc, name, Traits<T>::mem(), Traits<T>::file(), &value, where);
}
void write_attribute(hid_t loc, const char* name, const std::string& value, const std::string& where);

//! Writes a 1-D (cols == 0) or rows x cols dataset; large numeric ones (>= 1024 rows) are chunked and
//! shuffle+deflate(1) compressed when `compress` (lossless).
void write_dataset(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* data, hsize_t rows,
                   hsize_t cols, bool compress, const std::string& where);
template <class T>
void write_dataset(hid_t loc, const char* name, const std::vector<T>& v, hsize_t cols, const std::string& where)
{
    const hsize_t rows = cols == 0 ? v.size() : v.size() / cols;
    write_dataset(loc, name, Traits<T>::mem(), Traits<T>::file(), v.data(), rows, cols, true, where);
}
void write_dataset(hid_t loc, const char* name, const std::vector<std::string>& v, const std::string& where);
//! A string attribute "units" on the dataset `name` of `loc` ("m", "m/s", "1" for a count or an index).
void write_units(hid_t loc, const char* name, const char* units, const std::string& where);

// ---- reading -------------------------------------------------------------------------------------

//! True when `path` carries the HDF5 signature.
bool is_hdf5(const std::string& path, const std::string& where);
//! Opens a scalar attribute of the given type class (missing or mistyped: error).
Handle open_attribute(hid_t loc, const char* name, H5T_class_t cls, const std::string& where);
template <class T> T read_attribute(hid_t loc, const char* name, const std::string& where)
{
    const Handle attr = open_attribute(loc, name, Traits<T>::cls, where);
    T value{};
    check(H5Aread(attr, Traits<T>::mem(), &value), where, std::string("cannot read attribute '") + name + "'");
    return value;
}
std::string read_string_attribute(hid_t loc, const char* name, const std::string& where);

//! An open dataset whose type class and rank were checked; rows = first dimension.
struct OpenDataset {
    Handle set;
    Handle type;
    hsize_t rows;
};
OpenDataset open_dataset(hid_t file, const char* name, H5T_class_t cls, hsize_t cols, const std::string& where);

template <class T> std::vector<T> read_dataset(hid_t file, const char* name, hsize_t cols, const std::string& where)
{
    const OpenDataset d = open_dataset(file, name, Traits<T>::cls, cols, where);
    std::vector<T> out(d.rows * (cols > 0 ? cols : 1));
    if (!out.empty())
        check(H5Dread(d.set, Traits<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), where,
              std::string("cannot read dataset ") + name + " (truncated or corrupt file?)");
    return out;
}
std::vector<std::string> read_string_dataset(hid_t file, const char* name, const std::string& where);

//! Writes `path` atomically (core/io/atomic_file.hpp): a temp file gets the root attributes format and
//! the provenance, then whatever `body` writes; it is closed, fsync'ed and renamed into place.
void write_tagged_file(const std::string& path, const std::string& where, const std::string& format,
                       const Provenance& prov, const std::function<void(hid_t file)>& body);

//! Opens `path` read-only after checking that it exists, is a regular HDF5 file and carries the root
//! attribute format = `format`; `noun` names the kind of file in messages ("snapshot").
Handle open_tagged_file(const std::string& path, const std::string& where, const std::string& noun,
                        const std::string& format);

// ---- provenance ----------------------------------------------------------------------------------

//! Root attributes git_revision, kokkos_version, kokkos_backend, threads, seed, scene, command_line,
//! created_utc, resolved_config.
void write_provenance(hid_t file, const Provenance& p, const std::string& where);
Provenance read_provenance(hid_t file, const std::string& where);

}  // namespace stratadem::h5
