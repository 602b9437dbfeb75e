//! \file hdf5_util.cpp  RAII handles, typed attributes and datasets over the HDF5 C API.
#include "core/io/hdf5_util.hpp"

#include "core/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace stratadem::h5 {
namespace {

herr_t innermost_error(unsigned n, const H5E_error2_t* e, void* out)
{
    if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
    return 0;
}

//! The most specific message on HDF5's error stack (e.g. "truncated file: eof = ..."), then clears it.
std::string hdf5_detail()
{
    std::string detail;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &detail);
    H5Eclear2(H5E_DEFAULT);
    return detail;
}

//! Variable-length UTF-8 string type (file and memory).
Handle vl_string_type(const std::string& where)
{
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose, where, "cannot create string type");
    check(H5Tset_size(t, H5T_VARIABLE), where, "cannot create string type");
    check(H5Tset_cset(t, H5T_CSET_UTF8), where, "cannot create string type");
    return t;
}

constexpr hsize_t chunk_rows = 16384;        //!< rows per chunk of a compressed dataset
constexpr hsize_t compress_min_rows = 1024;  //!< smaller datasets stay contiguous (chunk indexes cost ~2 KiB each)

//! Reads n strings (variable- or fixed-length) through `read(mem_type, buffer)`.
template <class Read>
std::vector<std::string> read_strings(hid_t file_type, std::size_t n, Read read, const std::string& where,
                                      const std::string& what)
{
    std::vector<std::string> out(n);
    if (n == 0) return out;
    const htri_t variable = H5Tis_variable_str(file_type);
    if (variable < 0) fail_hdf5(where, what);
    if (variable > 0) {
        const Handle mem = vl_string_type(where);
        std::vector<char*> ptrs(n, nullptr);
        const herr_t rc = read(mem, ptrs.data());
        for (std::size_t i = 0; i < n; ++i)
            if (ptrs[i]) {
                out[i] = ptrs[i];
                H5free_memory(ptrs[i]);
            }
        check(rc, where, what);
    } else {
        const std::size_t size = H5Tget_size(file_type);
        const Handle mem(H5Tcopy(file_type), H5Tclose, where, what);
        std::vector<char> buf(n * size);
        check(read(mem, buf.data()), where, what);
        for (std::size_t i = 0; i < n; ++i) {
            const char* s = buf.data() + i * size;
            out[i].assign(s, strnlen(s, size));
        }
    }
    return out;
}

}  // namespace

QuietHdf5::QuietHdf5()
{
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietHdf5::~QuietHdf5()
{
    H5Eset_auto2(H5E_DEFAULT, func_, data_);
}

void fail(const std::string& where, const std::string& what)
{
    throw std::runtime_error(where + ": " + what);
}

void fail_hdf5(const std::string& where, const std::string& what)
{
    const std::string detail = hdf5_detail();
    fail(where, detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

void check(herr_t rc, const std::string& where, const std::string& what)
{
    if (rc < 0) fail_hdf5(where, what);
}

Handle::Handle(hid_t id, Closer closer, const std::string& where, const std::string& what) : id_(id), closer_(closer)
{
    if (id_ < 0) fail_hdf5(where, what);
}

herr_t Handle::close()
{
    const herr_t rc = id_ >= 0 ? closer_(id_) : 0;
    id_ = -1;
    return rc;
}

TempFileGuard::~TempFileGuard()
{
    if (!path_.empty()) ::unlink(path_.c_str());
}

// ---- writing -------------------------------------------------------------------------------------

Handle create_file(const std::string& temp, const std::string& where)
{
    return Handle(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, where,
                  "cannot create HDF5 file '" + temp + "'");
}

void write_units(hid_t loc, const char* name, const char* units, const std::string& where)
{
    const Handle d(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, where, std::string("cannot open dataset ") + name);
    write_attribute(d, "units", std::string(units), where);
}

Handle create_group(hid_t loc, const char* name, const std::string& where)
{
    return Handle(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, where,
                  std::string("cannot create group ") + name);
}

void write_attribute(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* value,
                     const std::string& where)
{
    const std::string what = std::string("cannot write attribute '") + name + "'";
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, where, what);
    Handle attr(H5Acreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, where, what);
    check(H5Awrite(attr, mem_type, value), where, what);
}

void write_attribute(hid_t loc, const char* name, const std::string& value, const std::string& where)
{
    const Handle type = vl_string_type(where);
    const char* p = value.c_str();
    write_attribute(loc, name, type, type, &p, where);
}

void write_dataset(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* data, hsize_t rows,
                   hsize_t cols, bool compress, const std::string& where)
{
    const std::string what = std::string("cannot write dataset '") + name + "'";
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {rows, cols};
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, where, what);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, where, what);
    if (compress && rows >= compress_min_rows && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
        const hsize_t chunk[2] = {std::min(rows, chunk_rows), cols};
        check(H5Pset_chunk(dcpl, rank, chunk), where, what);
        check(H5Pset_shuffle(dcpl), where, what);
        check(H5Pset_deflate(dcpl, 1), where, what);
    }
    Handle set(H5Dcreate2(loc, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, where, what);
    if (rows > 0) check(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), where, what);
}

void write_dataset(hid_t loc, const char* name, const std::vector<std::string>& v, const std::string& where)
{
    const Handle type = vl_string_type(where);
    std::vector<const char*> ptrs(v.size());
    std::transform(v.begin(), v.end(), ptrs.begin(), [](const std::string& s) { return s.c_str(); });
    write_dataset(loc, name, type, type, ptrs.data(), ptrs.size(), 0, false, where);
}

// ---- reading -------------------------------------------------------------------------------------

bool is_hdf5(const std::string& path, const std::string& where)
{
#if H5_VERSION_GE(1, 12, 0)
    const htri_t rc = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
    const htri_t rc = H5Fis_hdf5(path.c_str());
#endif
    if (rc < 0) fail_hdf5(where, "cannot read file");
    return rc > 0;
}

Handle open_attribute(hid_t loc, const char* name, H5T_class_t cls, const std::string& where)
{
    const std::string what = std::string("cannot read attribute '") + name + "'";
    const htri_t exists = H5Aexists(loc, name);
    if (exists < 0) fail_hdf5(where, what);
    if (exists == 0) fail(where, std::string("missing attribute '") + name + "'");
    Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, where, what);
    const Handle type(H5Aget_type(attr), H5Tclose, where, what);
    const Handle space(H5Aget_space(attr), H5Sclose, where, what);
    if (H5Tget_class(type) != cls || H5Sget_simple_extent_npoints(space) != 1)
        fail(where, std::string("attribute '") + name + "' has the wrong type or shape");
    return attr;
}

std::string read_string_attribute(hid_t loc, const char* name, const std::string& where)
{
    const Handle attr = open_attribute(loc, name, H5T_STRING, where);
    const Handle type(H5Aget_type(attr), H5Tclose, where, "cannot read attribute");
    const auto read = [&](hid_t mem, void* buf) { return H5Aread(attr, mem, buf); };
    return read_strings(type, 1, read, where, std::string("cannot read attribute '") + name + "'").front();
}

OpenDataset open_dataset(hid_t file, const char* name, H5T_class_t cls, hsize_t cols, const std::string& where)
{
    const std::string what = std::string("cannot open dataset ") + name;
    // H5Lexists needs each parent to exist, so check "/group" before "/group/set".
    const std::string full = name;
    for (std::size_t slash = full.find('/', 1);; slash = full.find('/', slash + 1)) {
        const std::string part = full.substr(0, slash);
        const htri_t exists = H5Lexists(file, part.c_str(), H5P_DEFAULT);
        if (exists < 0) fail_hdf5(where, what);
        if (exists == 0) fail(where, "missing " + part);
        if (slash == std::string::npos) break;
    }
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, where, what);
    Handle type(H5Dget_type(set), H5Tclose, where, what);
    const Handle space(H5Dget_space(set), H5Sclose, where, what);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    if (H5Tget_class(type) != cls || rank != (cols == 0 ? 1 : 2) ||
        H5Sget_simple_extent_dims(space, dims, nullptr) < 0 || (cols != 0 && dims[1] != cols))
        fail(where, std::string("dataset ") + name + " has the wrong type or shape");
    return {std::move(set), std::move(type), dims[0]};
}

std::vector<std::string> read_string_dataset(hid_t file, const char* name, const std::string& where)
{
    const OpenDataset d = open_dataset(file, name, H5T_STRING, 0, where);
    const auto read = [&](hid_t mem, void* buf) { return H5Dread(d.set, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); };
    return read_strings(d.type, d.rows, read, where, std::string("cannot read dataset ") + name);
}

void write_tagged_file(const std::string& path, const std::string& where, const std::string& format,
                       const Provenance& prov, const std::function<void(hid_t file)>& body)
{
    const QuietHdf5 quiet;
    const std::string temp = temp_path_for(path);
    TempFileGuard guard(temp);
    {
        Handle file = create_file(temp, where);
        write_attribute(file, "format", format, where);
        write_provenance(file, prov, where);
        body(file);
        check(file.close(), where, "cannot close HDF5 file '" + temp + "'");
    }
    commit_temp(temp, path);
    guard.release();
}

Handle open_tagged_file(const std::string& path, const std::string& where, const std::string& noun,
                        const std::string& format)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(where, std::string("cannot open: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail(where, "not a regular file");
    if (!is_hdf5(path, where)) fail(where, "not an HDF5 file (no HDF5 signature; empty or corrupt?)");
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, where,
                "cannot open HDF5 file (truncated or corrupt?)");
    const htri_t has_format = H5Aexists(file, "format");
    if (has_format < 0) fail_hdf5(where, "cannot read root attributes (truncated or corrupt?)");
    if (has_format == 0) fail(where, "not a stratadem " + noun + " (no 'format' attribute)");
    const std::string found = read_string_attribute(file, "format", where);
    if (found != format)
        fail(where, "not a stratadem " + noun + " (format '" + found + "', expected '" + format + "')");
    return file;
}

// ---- provenance ----------------------------------------------------------------------------------

void write_provenance(hid_t file, const Provenance& p, const std::string& where)
{
    write_attribute(file, "git_revision", p.git_revision, where);
    write_attribute(file, "kokkos_version", p.kokkos_version, where);
    write_attribute(file, "kokkos_backend", p.kokkos_backend, where);
    write_attribute(file, "threads", p.threads, where);
    write_attribute(file, "seed", p.seed, where);
    write_attribute(file, "scene", p.scene_name, where);
    write_attribute(file, "command_line", p.command_line, where);
    write_attribute(file, "created_utc", p.created_utc, where);
    write_attribute(file, "resolved_config", p.resolved_config, where);
}

Provenance read_provenance(hid_t file, const std::string& where)
{
    Provenance p;
    p.git_revision = read_string_attribute(file, "git_revision", where);
    p.kokkos_version = read_string_attribute(file, "kokkos_version", where);
    p.kokkos_backend = read_string_attribute(file, "kokkos_backend", where);
    p.threads = read_attribute<int>(file, "threads", where);
    p.seed = read_attribute<std::uint64_t>(file, "seed", where);
    p.scene_name = read_string_attribute(file, "scene", where);
    p.command_line = read_string_attribute(file, "command_line", where);
    p.created_utc = read_string_attribute(file, "created_utc", where);
    p.resolved_config = read_string_attribute(file, "resolved_config", where);
    return p;
}

}  // namespace stratadem::h5
