//! \file snapshot_io.cpp  HDF5 (C API) snapshot writer/reader and the XDMF index writer.
#include "snapshot_io.hpp"

#include "atomic_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace stratadem {
namespace {

// ---- error handling ------------------------------------------------------------------------------

//! Turns HDF5's automatic error-stack printing off for its lifetime and restores it afterwards.
class QuietHdf5 {
public:
    QuietHdf5()
    {
        H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
    QuietHdf5(const QuietHdf5&) = delete;
    QuietHdf5& operator=(const QuietHdf5&) = delete;

private:
    H5E_auto2_t func_ = nullptr;
    void* data_ = nullptr;
};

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

[[noreturn]] void fail(const std::string& path, const std::string& what)
{
    throw std::runtime_error("snapshot '" + path + "': " + what);
}

//! Like fail(), with HDF5's own reason appended when there is one.
[[noreturn]] void fail_hdf5(const std::string& path, const std::string& what)
{
    const std::string detail = hdf5_detail();
    fail(path, detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

void check(herr_t rc, const std::string& path, const std::string& what)
{
    if (rc < 0) fail_hdf5(path, what);
}

// ---- RAII handles --------------------------------------------------------------------------------

//! Owns one HDF5 identifier and closes it with the matching H5?close function.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer, const std::string& path, const std::string& what) : id_(id), closer_(closer)
    {
        if (id_ < 0) fail_hdf5(path, what);
    }
    Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle& operator=(Handle&&) = delete;
    ~Handle() { close(); }
    operator hid_t() const { return id_; }
    //! Closes now and returns the close status (for files, where closing flushes).
    herr_t close()
    {
        const herr_t rc = id_ >= 0 ? closer_(id_) : 0;
        id_ = -1;
        return rc;
    }

private:
    hid_t id_;
    Closer closer_;
};

//! Removes a temp file unless released (the write finished and was committed).
class TempFileGuard {
public:
    explicit TempFileGuard(std::string path) : path_(std::move(path)) {}
    ~TempFileGuard()
    {
        if (!path_.empty()) ::unlink(path_.c_str());
    }
    void release() { path_.clear(); }

private:
    std::string path_;
};

// ---- types ---------------------------------------------------------------------------------------

template <class T> struct H5Traits;
template <> struct H5Traits<double> {
    static hid_t mem() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
    static constexpr H5T_class_t cls = H5T_FLOAT;
};
static_assert(sizeof(int) == 4, "int datasets are stored as int32");
template <> struct H5Traits<int> {
    static hid_t mem() { return H5T_NATIVE_INT; }
    static hid_t file() { return H5T_STD_I32LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct H5Traits<std::int64_t> {
    static hid_t mem() { return H5T_NATIVE_INT64; }
    static hid_t file() { return H5T_STD_I64LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct H5Traits<std::uint64_t> {
    static hid_t mem() { return H5T_NATIVE_UINT64; }
    static hid_t file() { return H5T_STD_U64LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};
template <> struct H5Traits<std::uint8_t> {
    static hid_t mem() { return H5T_NATIVE_UINT8; }
    static hid_t file() { return H5T_STD_U8LE; }
    static constexpr H5T_class_t cls = H5T_INTEGER;
};

//! Variable-length UTF-8 string type (file and memory).
Handle vl_string_type(const std::string& path)
{
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose, path, "cannot create string type");
    check(H5Tset_size(t, H5T_VARIABLE), path, "cannot create string type");
    check(H5Tset_cset(t, H5T_CSET_UTF8), path, "cannot create string type");
    return t;
}

// ---- writing -------------------------------------------------------------------------------------

constexpr hsize_t chunk_rows = 16384;     //!< rows per chunk of a compressed dataset
constexpr hsize_t compress_min_rows = 1024;  //!< smaller datasets stay contiguous (chunk indexes cost ~2 KiB each)

//! Writes a scalar attribute.
void write_attribute(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* value,
                     const std::string& path)
{
    const std::string what = std::string("cannot write attribute '") + name + "'";
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, path, what);
    Handle attr(H5Acreate2(loc, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, path, what);
    check(H5Awrite(attr, mem_type, value), path, what);
}

template <class T> void write_attribute(hid_t loc, const char* name, T value, const std::string& path)
{
    write_attribute(loc, name, H5Traits<T>::mem(), H5Traits<T>::file(), &value, path);
}

void write_attribute(hid_t loc, const char* name, const std::string& value, const std::string& path)
{
    const Handle type = vl_string_type(path);
    const char* p = value.c_str();
    write_attribute(loc, name, type, type, &p, path);
}

//! Writes a 1-D (cols == 0) or rows x cols dataset; large numeric ones are chunked and compressed.
void write_dataset(hid_t loc, const char* name, hid_t mem_type, hid_t file_type, const void* data, hsize_t rows,
                   hsize_t cols, bool compress, const std::string& path)
{
    const std::string what = std::string("cannot write dataset '") + name + "'";
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {rows, cols};
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, path, what);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path, what);
    if (compress && rows >= compress_min_rows && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
        const hsize_t chunk[2] = {std::min(rows, chunk_rows), cols};
        check(H5Pset_chunk(dcpl, rank, chunk), path, what);
        check(H5Pset_shuffle(dcpl), path, what);
        check(H5Pset_deflate(dcpl, 1), path, what);
    }
    Handle set(H5Dcreate2(loc, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, path, what);
    if (rows > 0) check(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path, what);
}

template <class T>
void write_dataset(hid_t loc, const char* name, const std::vector<T>& v, hsize_t cols, const std::string& path)
{
    const hsize_t rows = cols == 0 ? v.size() : v.size() / cols;
    write_dataset(loc, name, H5Traits<T>::mem(), H5Traits<T>::file(), v.data(), rows, cols, true, path);
}

void write_dataset(hid_t loc, const char* name, const std::vector<std::string>& v, const std::string& path)
{
    const Handle type = vl_string_type(path);
    std::vector<const char*> ptrs(v.size());
    std::transform(v.begin(), v.end(), ptrs.begin(), [](const std::string& s) { return s.c_str(); });
    write_dataset(loc, name, type, type, ptrs.data(), ptrs.size(), 0, false, path);
}

//! Interleaves (a, b, 0) triples for N x 3 position/velocity datasets.
std::vector<double> xyz(const std::vector<double>& a, const std::vector<double>& b)
{
    std::vector<double> out(3 * a.size(), 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        out[3 * i] = a[i];
        out[3 * i + 1] = b[i];
    }
    return out;
}

void check_lengths(const Frame& f, const std::string& path)
{
    const std::size_t n = f.x.size();
    const std::pair<const char*, std::size_t> particle[] = {
        {"y", f.y.size()},           {"vx", f.vx.size()},           {"vy", f.vy.size()},
        {"radius", f.radius.size()}, {"material", f.material.size()}, {"layer", f.layer.size()},
        {"package", f.package.size()}, {"body", f.body.size()},     {"id", f.id.size()}};
    for (const auto& [name, size] : particle)
        if (size != n)
            fail(path, "Frame." + std::string(name) + " has " + std::to_string(size) + " entries, x has " +
                           std::to_string(n));
    if (f.bond_b.size() != f.bond_a.size() || f.bond_broken.size() != f.bond_a.size())
        fail(path, "Frame.bond_a, bond_b and bond_broken differ in length");
}

// ---- reading -------------------------------------------------------------------------------------

//! Reads n strings (variable- or fixed-length) through `read(mem_type, buffer)`.
template <class Read>
std::vector<std::string> read_strings(hid_t file_type, std::size_t n, Read read, const std::string& path,
                                      const std::string& what)
{
    std::vector<std::string> out(n);
    if (n == 0) return out;
    const htri_t variable = H5Tis_variable_str(file_type);
    if (variable < 0) fail_hdf5(path, what);
    if (variable > 0) {
        const Handle mem = vl_string_type(path);
        std::vector<char*> ptrs(n, nullptr);
        const herr_t rc = read(mem, ptrs.data());
        for (std::size_t i = 0; i < n; ++i)
            if (ptrs[i]) {
                out[i] = ptrs[i];
                H5free_memory(ptrs[i]);
            }
        check(rc, path, what);
    } else {
        const std::size_t size = H5Tget_size(file_type);
        const Handle mem(H5Tcopy(file_type), H5Tclose, path, what);
        std::vector<char> buf(n * size);
        check(read(mem, buf.data()), path, what);
        for (std::size_t i = 0; i < n; ++i) {
            const char* s = buf.data() + i * size;
            out[i].assign(s, strnlen(s, size));
        }
    }
    return out;
}

//! Opens a scalar root attribute of the given type class.
Handle open_attribute(hid_t loc, const char* name, H5T_class_t cls, const std::string& path)
{
    const std::string what = std::string("cannot read attribute '") + name + "'";
    const htri_t exists = H5Aexists(loc, name);
    if (exists < 0) fail_hdf5(path, what);
    if (exists == 0) fail(path, std::string("missing attribute '") + name + "'");
    Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, path, what);
    const Handle type(H5Aget_type(attr), H5Tclose, path, what);
    const Handle space(H5Aget_space(attr), H5Sclose, path, what);
    if (H5Tget_class(type) != cls || H5Sget_simple_extent_npoints(space) != 1)
        fail(path, std::string("attribute '") + name + "' has the wrong type or shape");
    return attr;
}

template <class T> T read_attribute(hid_t loc, const char* name, const std::string& path)
{
    const Handle attr = open_attribute(loc, name, H5Traits<T>::cls, path);
    T value{};
    check(H5Aread(attr, H5Traits<T>::mem(), &value), path, std::string("cannot read attribute '") + name + "'");
    return value;
}

std::string read_string_attribute(hid_t loc, const char* name, const std::string& path)
{
    const Handle attr = open_attribute(loc, name, H5T_STRING, path);
    const Handle type(H5Aget_type(attr), H5Tclose, path, "cannot read attribute");
    const auto read = [&](hid_t mem, void* buf) { return H5Aread(attr, mem, buf); };
    return read_strings(type, 1, read, path, std::string("cannot read attribute '") + name + "'").front();
}

//! An open dataset whose type class and rank were checked; rows = first dimension.
struct OpenDataset {
    Handle set;
    Handle type;
    hsize_t rows;
};

OpenDataset open_dataset(hid_t file, const char* name, H5T_class_t cls, hsize_t cols, const std::string& path)
{
    const std::string what = std::string("cannot open dataset ") + name;
    // H5Lexists needs each parent to exist, so check "/group" before "/group/set".
    const std::string full = name;
    for (std::size_t slash = full.find('/', 1);; slash = full.find('/', slash + 1)) {
        const std::string part = full.substr(0, slash);
        const htri_t exists = H5Lexists(file, part.c_str(), H5P_DEFAULT);
        if (exists < 0) fail_hdf5(path, what);
        if (exists == 0) fail(path, "missing " + part);
        if (slash == std::string::npos) break;
    }
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, path, what);
    Handle type(H5Dget_type(set), H5Tclose, path, what);
    const Handle space(H5Dget_space(set), H5Sclose, path, what);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    if (H5Tget_class(type) != cls || rank != (cols == 0 ? 1 : 2) ||
        H5Sget_simple_extent_dims(space, dims, nullptr) < 0 || (cols != 0 && dims[1] != cols))
        fail(path, std::string("dataset ") + name + " has the wrong type or shape");
    return {std::move(set), std::move(type), dims[0]};
}

template <class T>
std::vector<T> read_dataset(hid_t file, const char* name, hsize_t cols, const std::string& path)
{
    const OpenDataset d = open_dataset(file, name, H5Traits<T>::cls, cols, path);
    std::vector<T> out(d.rows * std::max<hsize_t>(cols, 1));
    if (!out.empty())
        check(H5Dread(d.set, H5Traits<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path,
              std::string("cannot read dataset ") + name + " (truncated or corrupt file?)");
    return out;
}

std::vector<std::string> read_string_dataset(hid_t file, const char* name, const std::string& path)
{
    const OpenDataset d = open_dataset(file, name, H5T_STRING, 0, path);
    const auto read = [&](hid_t mem, void* buf) { return H5Dread(d.set, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); };
    return read_strings(d.type, d.rows, read, path, std::string("cannot read dataset ") + name);
}

bool is_hdf5(const std::string& path)
{
#if H5_VERSION_GE(1, 12, 0)
    const htri_t rc = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
    const htri_t rc = H5Fis_hdf5(path.c_str());
#endif
    if (rc < 0) fail_hdf5(path, "cannot read file");
    return rc > 0;
}

//! Opens a snapshot read-only after checking that it exists, is HDF5 and carries our format tag.
Handle open_snapshot(const std::string& path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail(path, "not a regular file");
    if (!is_hdf5(path)) fail(path, "not an HDF5 file (no HDF5 signature; empty or corrupt?)");
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path,
                "cannot open HDF5 file (truncated or corrupt?)");
    const htri_t has_format = H5Aexists(file, "format");
    if (has_format < 0) fail_hdf5(path, "cannot read root attributes (truncated or corrupt?)");
    if (has_format == 0) fail(path, "not a stratadem snapshot (no 'format' attribute)");
    const std::string format = read_string_attribute(file, "format", path);
    if (format != snapshot_format)
        fail(path, "not a stratadem snapshot (format '" + format + "', expected '" + snapshot_format + "')");
    return file;
}

Provenance read_provenance_attributes(hid_t file, const std::string& path)
{
    Provenance p;
    p.git_revision = read_string_attribute(file, "git_revision", path);
    p.kokkos_version = read_string_attribute(file, "kokkos_version", path);
    p.kokkos_backend = read_string_attribute(file, "kokkos_backend", path);
    p.threads = read_attribute<int>(file, "threads", path);
    p.seed = read_attribute<std::uint64_t>(file, "seed", path);
    p.scene_name = read_string_attribute(file, "scene", path);
    p.command_line = read_string_attribute(file, "command_line", path);
    p.created_utc = read_string_attribute(file, "created_utc", path);
    p.resolved_config = read_string_attribute(file, "resolved_config", path);
    return p;
}

//! Splits N x 3 triples into their first two components.
void split_xy(const std::vector<double>& xyz, std::vector<double>& a, std::vector<double>& b)
{
    const std::size_t n = xyz.size() / 3;
    a.resize(n);
    b.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = xyz[3 * i];
        b[i] = xyz[3 * i + 1];
    }
}

// ---- XDMF ----------------------------------------------------------------------------------------

std::string xml_escape(const std::string& s)
{
    std::string out;
    for (const char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

//! Shortest decimal text that reads back as the same double.
std::string exact_decimal(double v)
{
    char buf[32];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

} // namespace

void write_snapshot(const std::string& path, const Frame& f, const Provenance& prov)
{
    check_lengths(f, path);
    const QuietHdf5 quiet;
    const std::string temp = temp_path_for(path);
    TempFileGuard guard(temp);
    {
        Handle file(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, path,
                    "cannot create HDF5 file '" + temp + "'");
        write_attribute(file, "format", std::string(snapshot_format), path);
        write_attribute(file, "git_revision", prov.git_revision, path);
        write_attribute(file, "kokkos_version", prov.kokkos_version, path);
        write_attribute(file, "kokkos_backend", prov.kokkos_backend, path);
        write_attribute(file, "threads", prov.threads, path);
        write_attribute(file, "seed", prov.seed, path);
        write_attribute(file, "scene", prov.scene_name, path);
        write_attribute(file, "command_line", prov.command_line, path);
        write_attribute(file, "created_utc", prov.created_utc, path);
        write_attribute(file, "resolved_config", prov.resolved_config, path);
        write_attribute(file, "step", f.step, path);
        write_attribute(file, "time", f.time, path);
        write_attribute(file, "slip", f.slip, path);
        write_attribute(file, "label", f.label, path);

        const auto group = [&](const char* name) {
            return Handle(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path,
                          std::string("cannot create group ") + name);
        };
        {
            const Handle g = group("particles");
            std::vector<std::int64_t> vertex(f.x.size());
            std::iota(vertex.begin(), vertex.end(), std::int64_t{0});
            write_dataset(g, "position", xyz(f.x, f.y), 3, path);
            write_dataset(g, "velocity", xyz(f.vx, f.vy), 3, path);
            write_dataset(g, "radius", f.radius, 0, path);
            write_dataset(g, "material", f.material, 0, path);
            write_dataset(g, "layer", f.layer, 0, path);
            write_dataset(g, "package", f.package, 0, path);
            write_dataset(g, "body", f.body, 0, path);
            write_dataset(g, "id", f.id, 0, path);
            write_dataset(g, "vertex", vertex, 0, path);
        }
        {
            const Handle g = group("bonds");
            write_dataset(g, "a", f.bond_a, 0, path);
            write_dataset(g, "b", f.bond_b, 0, path);
            write_dataset(g, "broken", f.bond_broken, 0, path);
        }
        {
            const Handle g = group("materials");
            write_dataset(g, "names", f.material_names, path);
        }
        check(file.close(), path, "cannot close HDF5 file '" + temp + "'");
    }
    commit_temp(temp, path);
    guard.release();
}

Frame read_snapshot(const std::string& path)
{
    const QuietHdf5 quiet;
    const Handle file = open_snapshot(path);
    Frame f;
    f.step = read_attribute<std::int64_t>(file, "step", path);
    f.time = read_attribute<double>(file, "time", path);
    f.slip = read_attribute<double>(file, "slip", path);
    f.label = read_string_attribute(file, "label", path);
    split_xy(read_dataset<double>(file, "/particles/position", 3, path), f.x, f.y);
    split_xy(read_dataset<double>(file, "/particles/velocity", 3, path), f.vx, f.vy);
    f.radius = read_dataset<double>(file, "/particles/radius", 0, path);
    f.material = read_dataset<int>(file, "/particles/material", 0, path);
    f.layer = read_dataset<int>(file, "/particles/layer", 0, path);
    f.package = read_dataset<int>(file, "/particles/package", 0, path);
    f.body = read_dataset<int>(file, "/particles/body", 0, path);
    f.id = read_dataset<std::int64_t>(file, "/particles/id", 0, path);
    f.bond_a = read_dataset<std::int64_t>(file, "/bonds/a", 0, path);
    f.bond_b = read_dataset<std::int64_t>(file, "/bonds/b", 0, path);
    f.bond_broken = read_dataset<std::uint8_t>(file, "/bonds/broken", 0, path);
    f.material_names = read_string_dataset(file, "/materials/names", path);
    check_lengths(f, path);
    return f;
}

Provenance read_provenance(const std::string& path)
{
    const QuietHdf5 quiet;
    const Handle file = open_snapshot(path);
    return read_provenance_attributes(file, path);
}

void write_xdmf(const std::string& xdmf_path, const std::vector<std::pair<std::string, double>>& snapshots,
                const std::vector<std::int64_t>& counts)
{
    const auto bad = [&](const std::string& what) {
        throw std::runtime_error("XDMF '" + xdmf_path + "': " + what);
    };
    if (snapshots.size() != counts.size())
        bad(std::to_string(snapshots.size()) + " snapshots but " + std::to_string(counts.size()) + " counts");

    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
        const std::string& file = snapshots[i].first;
        if (counts[i] < 0) bad("negative particle count for " + file);
        if (file.empty() || file.find(':') != std::string::npos)
            bad("snapshot file name '" + file + "' is empty or contains ':'");
        const std::string n = std::to_string(counts[i]);
        const std::string h5 = xml_escape(file);
        // One HDF DataItem: Dimensions "N" or "N 3"; type from NumberType/Precision.
        const auto item = [&](const char* set, const char* dims_suffix, const char* type, int precision) {
            x << "          <DataItem Dimensions=\"" << n << dims_suffix << "\" NumberType=\"" << type
              << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5 << ":/particles/" << set
              << "</DataItem>\n";
        };
        const auto attribute = [&](const char* name, const char* kind, const char* dims_suffix, const char* type,
                                   int precision) {
            x << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"Node\">\n";
            item(name, dims_suffix, type, precision);
            x << "        </Attribute>\n";
        };
        x << "      <Grid Name=\"" << xml_escape(file) << "\" GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << exact_decimal(snapshots[i].second) << "\"/>\n"
          << "        <Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" NumberOfElements=\"" << n
          << "\">\n";
        item("vertex", "", "Int", 8);  // explicit connectivity 0..N-1 (XDMF 3 readers need it for cells)
        x << "        </Topology>\n"
          << "        <Geometry GeometryType=\"XYZ\">\n";
        item("position", " 3", "Float", 8);
        x << "        </Geometry>\n";
        attribute("radius", "Scalar", "", "Float", 8);
        attribute("material", "Scalar", "", "Int", 4);
        attribute("layer", "Scalar", "", "Int", 4);
        attribute("package", "Scalar", "", "Int", 4);
        attribute("body", "Scalar", "", "Int", 4);
        attribute("velocity", "Vector", " 3", "Float", 8);
        x << "      </Grid>\n";
    }
    x << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";
    write_file_atomically(xdmf_path, x.str());
}

} // namespace stratadem
