//! \file checkpoint_io.cpp  HDF5 checkpoint writer/reader with a content checksum.
#include "core/io/checkpoint_io.hpp"

#include "core/io/hdf5_util.hpp"

#include <stdexcept>

namespace stratadem {
namespace {

using namespace h5;

std::string where_of(const std::string& path)
{
    return "checkpoint '" + path + "'";
}

//! FNV-1a 64, fed piece by piece.
struct Fnv {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    void bytes(const void* p, std::size_t n)
    {
        const auto* c = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 0x100000001b3ULL;
    }
    void entry(const std::string& name, const void* data, std::size_t n, std::size_t elem)
    {
        bytes(name.data(), name.size() + 1);  // with its terminating 0
        const std::uint64_t len = n;
        bytes(&len, sizeof len);
        bytes(data, n * elem);
    }
};

template <class T> std::vector<std::string> names_of(const std::map<std::string, T>& m)
{
    std::vector<std::string> out;
    for (const auto& kv : m) out.push_back(kv.first);
    return out;
}

template <class M>
const typename M::mapped_type& lookup(const M& m, const std::string& k, const Checkpoint& c, const char* kind)
{
    const auto it = m.find(k);
    if (it == m.end())
        throw std::runtime_error(where_of(c.source.empty() ? "(in memory)" : c.source) + ": missing " + kind +
                                 " entry '" + k + "' (written by another version?)");
    return it->second;
}

template <class T> T scalar(const std::vector<T>& v, const std::string& k, const Checkpoint& c)
{
    if (v.size() != 1)
        throw std::runtime_error(where_of(c.source) + ": entry '" + k + "' has " + std::to_string(v.size()) +
                                 " values, expected 1");
    return v[0];
}

}  // namespace

const std::vector<double>& Checkpoint::f64s(const std::string& k) const
{
    return lookup(f64, k, *this, "float64");
}
const std::vector<int>& Checkpoint::i32s(const std::string& k) const
{
    return lookup(i32, k, *this, "int32");
}
const std::vector<std::int64_t>& Checkpoint::i64s(const std::string& k) const
{
    return lookup(i64, k, *this, "int64");
}
double Checkpoint::real(const std::string& k) const
{
    return scalar(f64s(k), k, *this);
}
int Checkpoint::int32(const std::string& k) const
{
    return scalar(i32s(k), k, *this);
}
std::int64_t Checkpoint::int64(const std::string& k) const
{
    return scalar(i64s(k), k, *this);
}
const std::string& Checkpoint::str(const std::string& k) const
{
    return lookup(text, k, *this, "text");
}
bool Checkpoint::has(const std::string& k) const
{
    return f64.count(k) || i32.count(k) || i64.count(k) || text.count(k);
}

std::uint64_t checkpoint_checksum(const Checkpoint& c)
{
    Fnv f;
    for (const auto& [k, v] : c.f64) f.entry(k, v.data(), v.size(), sizeof(double));
    for (const auto& [k, v] : c.i32) f.entry(k, v.data(), v.size(), sizeof(int));
    for (const auto& [k, v] : c.i64) f.entry(k, v.data(), v.size(), sizeof(std::int64_t));
    for (const auto& [k, v] : c.text) f.entry(k, v.data(), v.size(), 1);
    return f.h;
}

void write_checkpoint(const std::string& path, const Checkpoint& c, const Provenance& prov)
{
    const std::string w = where_of(path);
    write_tagged_file(path, w, checkpoint_format, prov, [&](hid_t file) {
        write_attribute(file, "checksum", checkpoint_checksum(c), w);
        write_dataset(file, "index.f64", names_of(c.f64), w);
        write_dataset(file, "index.i32", names_of(c.i32), w);
        write_dataset(file, "index.i64", names_of(c.i64), w);
        write_dataset(file, "index.text", names_of(c.text), w);
        for (const auto& [k, v] : c.f64) write_dataset(file, k.c_str(), v, 0, w);
        for (const auto& [k, v] : c.i32) write_dataset(file, k.c_str(), v, 0, w);
        for (const auto& [k, v] : c.i64) write_dataset(file, k.c_str(), v, 0, w);
        for (const auto& [k, v] : c.text) write_dataset(file, k.c_str(), std::vector<std::string>{v}, w);
        write_attribute(file, "complete", 1, w);  // last: a file without it was never finished
    });
}

Checkpoint read_checkpoint(const std::string& path, Provenance* prov)
{
    const std::string w = where_of(path);
    const QuietHdf5 quiet;
    const Handle file = open_tagged_file(path, w, "checkpoint", checkpoint_format);
    if (read_attribute<int>(file, "complete", w) != 1) fail(w, "not marked complete");
    Checkpoint c;
    c.source = path;
    for (const auto& k : read_string_dataset(file, "index.f64", w))
        c.f64[k] = read_dataset<double>(file, k.c_str(), 0, w);
    for (const auto& k : read_string_dataset(file, "index.i32", w)) c.i32[k] = read_dataset<int>(file, k.c_str(), 0, w);
    for (const auto& k : read_string_dataset(file, "index.i64", w))
        c.i64[k] = read_dataset<std::int64_t>(file, k.c_str(), 0, w);
    for (const auto& k : read_string_dataset(file, "index.text", w)) {
        const auto v = read_string_dataset(file, k.c_str(), w);
        if (v.size() != 1) fail(w, "text entry '" + k + "' is not one string");
        c.text[k] = v[0];
    }
    const std::uint64_t stored = read_attribute<std::uint64_t>(file, "checksum", w);
    if (checkpoint_checksum(c) != stored) fail(w, "checksum mismatch: the file is damaged");
    if (prov) *prov = h5::read_provenance(file, w);
    return c;
}

}  // namespace stratadem
