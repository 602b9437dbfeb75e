//! \file snapshot_io.cpp  HDF5 (C API) snapshot writer/reader and the XDMF index writer.
#include "core/io/snapshot_io.hpp"

#include "core/io/atomic_file.hpp"
#include "core/io/hdf5_util.hpp"

#include <hdf5.h>

#include <unordered_map>
#include <utility>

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

using namespace h5;

//! How messages name a snapshot file.
std::string where_of(const std::string& path)
{
    return "snapshot '" + path + "'";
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
    const std::pair<const char*, std::size_t> particle[] = {{"y", f.y.size()},
                                                            {"vx", f.vx.size()},
                                                            {"vy", f.vy.size()},
                                                            {"radius", f.radius.size()},
                                                            {"material", f.material.size()},
                                                            {"layer", f.layer.size()},
                                                            {"package", f.package.size()},
                                                            {"body", f.body.size()},
                                                            {"id", f.id.size()}};
    for (const auto& [name, size] : particle)
        if (size != n)
            fail(where_of(path), "Frame." + std::string(name) + " has " + std::to_string(size) + " entries, x has " +
                                     std::to_string(n));
    if (f.bond_b.size() != f.bond_a.size() || f.bond_broken.size() != f.bond_a.size())
        fail(where_of(path), "Frame.bond_a, bond_b and bond_broken differ in length");
}

//! Each bond's two particles as rows of this frame (M x 2, row-major), for the XDMF's Polyline cells.
std::vector<std::int64_t> bond_vertices(const Frame& f, const std::string& path)
{
    std::unordered_map<std::int64_t, std::int64_t> row;
    row.reserve(f.id.size());
    for (std::size_t i = 0; i < f.id.size(); ++i) row.emplace(f.id[i], static_cast<std::int64_t>(i));
    std::vector<std::int64_t> v;
    v.reserve(2 * f.bond_a.size());
    for (std::size_t b = 0; b < f.bond_a.size(); ++b)
        for (const std::int64_t id : {f.bond_a[b], f.bond_b[b]}) {
            const auto it = row.find(id);
            if (it == row.end())
                fail(where_of(path), "bond " + std::to_string(b) + " names particle id " + std::to_string(id) +
                                         ", which is not in the frame");
            v.push_back(it->second);
        }
    return v;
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
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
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

}  // namespace

void write_snapshot(const std::string& path, const Frame& f, const Provenance& prov)
{
    check_lengths(f, path);
    const std::string w = where_of(path);
    write_tagged_file(path, w, snapshot_format, prov, [&](hid_t file) {
        write_attribute(file, "step", f.step, w);
        write_attribute(file, "time", f.time, w);
        write_attribute(file, "slip", f.slip, w);
        write_attribute(file, "label", f.label, w);
        write_attribute(file, "sea_level", f.sea_level, w);
        {
            const Handle g = create_group(file, "particles", w);
            std::vector<std::int64_t> vertex(f.x.size());
            std::iota(vertex.begin(), vertex.end(), std::int64_t{0});
            write_dataset(g, "position", xyz(f.x, f.y), 3, w);
            write_dataset(g, "velocity", xyz(f.vx, f.vy), 3, w);
            write_dataset(g, "radius", f.radius, 0, w);
            write_dataset(g, "material", f.material, 0, w);
            write_dataset(g, "layer", f.layer, 0, w);
            write_dataset(g, "package", f.package, 0, w);
            write_dataset(g, "body", f.body, 0, w);
            write_dataset(g, "id", f.id, 0, w);
            write_dataset(g, "vertex", vertex, 0, w);
            // units of every dataset (docs/output-format.md); "1": a count, an index or a flag
            for (const auto& [name, units] : {std::pair{"position", "m"},
                                              {"velocity", "m/s"},
                                              {"radius", "m"},
                                              {"material", "1"},
                                              {"layer", "1"},
                                              {"package", "1"},
                                              {"body", "1"},
                                              {"id", "1"},
                                              {"vertex", "1"}})
                write_units(g, name, units, w);
        }
        {
            const Handle g = create_group(file, "bonds", w);
            write_dataset(g, "a", f.bond_a, 0, w);
            write_dataset(g, "b", f.bond_b, 0, w);
            write_dataset(g, "broken", f.bond_broken, 0, w);
            write_dataset(g, "vertex", bond_vertices(f, path), 2, w);  // the XDMF's two-node cells
            for (const char* name : {"a", "b", "broken", "vertex"}) write_units(g, name, "1", w);
        }
        const Handle g = create_group(file, "materials", w);
        write_dataset(g, "names", f.material_names, w);
        write_units(g, "names", "text", w);
    });
}

Frame read_snapshot(const std::string& path)
{
    const std::string w = where_of(path);
    const QuietHdf5 quiet;
    const Handle file = open_tagged_file(path, w, "snapshot", snapshot_format);
    Frame f;
    f.step = read_attribute<std::int64_t>(file, "step", w);
    f.time = read_attribute<double>(file, "time", w);
    f.slip = read_attribute<double>(file, "slip", w);
    f.label = read_string_attribute(file, "label", w);
    if (H5Aexists(file, "sea_level") > 0) f.sea_level = read_attribute<double>(file, "sea_level", w);  // since 2026-12
    split_xy(read_dataset<double>(file, "/particles/position", 3, w), f.x, f.y);
    split_xy(read_dataset<double>(file, "/particles/velocity", 3, w), f.vx, f.vy);
    f.radius = read_dataset<double>(file, "/particles/radius", 0, w);
    f.material = read_dataset<int>(file, "/particles/material", 0, w);
    f.layer = read_dataset<int>(file, "/particles/layer", 0, w);
    f.package = read_dataset<int>(file, "/particles/package", 0, w);
    f.body = read_dataset<int>(file, "/particles/body", 0, w);
    f.id = read_dataset<std::int64_t>(file, "/particles/id", 0, w);
    f.bond_a = read_dataset<std::int64_t>(file, "/bonds/a", 0, w);
    f.bond_b = read_dataset<std::int64_t>(file, "/bonds/b", 0, w);
    f.bond_broken = read_dataset<std::uint8_t>(file, "/bonds/broken", 0, w);
    f.material_names = read_string_dataset(file, "/materials/names", w);
    check_lengths(f, path);
    return f;
}

Provenance read_provenance(const std::string& path)
{
    const std::string w = where_of(path);
    const QuietHdf5 quiet;
    const Handle file = open_tagged_file(path, w, "snapshot", snapshot_format);
    return h5::read_provenance(file, w);
}

XdmfEntry xdmf_entry_of(const std::string& path, const std::string& file)
{
    const std::string w = where_of(path);
    const QuietHdf5 quiet;
    const Handle h = open_tagged_file(path, w, "snapshot", snapshot_format);
    XdmfEntry e;
    e.file = file;
    e.time = read_attribute<double>(h, "time", w);
    e.slip = read_attribute<double>(h, "slip", w);
    e.particles = static_cast<std::int64_t>(open_dataset(h, "/particles/id", H5T_INTEGER, 0, w).rows);
    e.bonds = static_cast<std::int64_t>(open_dataset(h, "/bonds/a", H5T_INTEGER, 0, w).rows);
    return e;
}

void write_xdmf(const std::string& xdmf_path, const std::vector<XdmfEntry>& entries, bool slip_as_time)
{
    const auto bad = [&](const std::string& what) { throw std::runtime_error("XDMF '" + xdmf_path + "': " + what); };
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const XdmfEntry& e : entries) {
        if (e.particles < 0 || e.bonds < 0) bad("negative particle or bond count for " + e.file);
        if (e.file.empty() || e.file.find(':') != std::string::npos)
            bad("file name '" + e.file + "' is empty or contains ':'");
        const std::string n = std::to_string(e.particles), m = std::to_string(e.bonds);
        const std::string h5 = xml_escape(e.file);
        // One HDF DataItem: Dimensions "rows" or "rows cols"; type from NumberType/Precision.
        const auto item = [&](const std::string& rows, const char* set, const char* dims_suffix, const char* type,
                              int precision) {
            x << "            <DataItem Dimensions=\"" << rows << dims_suffix << "\" NumberType=\"" << type
              << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5 << ":" << set << "</DataItem>\n";
        };
        const auto node = [&](const char* name, const char* kind, const char* dims_suffix, const char* type,
                              int precision) {
            x << "          <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"Node\">\n";
            item(n, (std::string("/particles/") + name).c_str(), dims_suffix, type, precision);
            x << "          </Attribute>\n";
        };
        const auto grid_value = [&](const char* name, double v) {
            x << "          <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Grid\">\n"
              << "            <DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
              << exact_decimal(v) << "</DataItem>\n"
              << "          </Attribute>\n";
        };
        const auto geometry = [&] {
            x << "          <Geometry GeometryType=\"XYZ\">\n";
            item(n, "/particles/position", " 3", "Float", 8);
            x << "          </Geometry>\n";
        };
        x << "      <Grid Name=\"" << h5 << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
          << "        <Time Value=\"" << exact_decimal(slip_as_time ? e.slip : e.time) << "\"/>\n"
          << "        <Grid Name=\"particles\" GridType=\"Uniform\">\n"
          << "          <Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" NumberOfElements=\"" << n
          << "\">\n";
        item(n, "/particles/vertex", "", "Int", 8);  // explicit connectivity 0..N-1 (XDMF 3 readers need it)
        x << "          </Topology>\n";
        geometry();
        node("id", "Scalar", "", "Int", 8);
        node("radius", "Scalar", "", "Float", 8);
        node("material", "Scalar", "", "Int", 4);
        node("layer", "Scalar", "", "Int", 4);
        node("package", "Scalar", "", "Int", 4);
        node("body", "Scalar", "", "Int", 4);
        node("velocity", "Vector", " 3", "Float", 8);
        grid_value("slip", e.slip);
        grid_value("time", e.time);
        x << "        </Grid>\n";
        if (e.bonds > 0) {
            x << "        <Grid Name=\"bonds\" GridType=\"Uniform\">\n"
              << "          <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" << m
              << "\">\n";
            item(m, "/bonds/vertex", " 2", "Int", 8);
            x << "          </Topology>\n";
            geometry();
            x << "          <Attribute Name=\"broken\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
            item(m, "/bonds/broken", "", "UChar", 1);
            x << "          </Attribute>\n"
              << "        </Grid>\n";
        }
        x << "      </Grid>\n";
    }
    x << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";
    write_file_atomically(xdmf_path, x.str());
}

}  // namespace stratadem
