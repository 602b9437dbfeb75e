// Snapshot HDF5 I/O, atomic file writes, provenance and the XDMF index.
#include "core/io/atomic_file.hpp"
#include "core/io/provenance.hpp"
#include "core/io/snapshot_io.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace stratadem;

namespace {

using stratadem::testing::TempDir;

Frame small_frame()
{
    Frame f;
    f.step = 123456789012LL;
    f.time = 0.1 + 0.2;  // not exactly representable in decimal: tests bit-exact storage
    f.slip = 1.0 / 3.0;
    f.label = "end of early growth";
    f.x = {0.0, 1.5e-3, -2.0 / 7.0, std::nextafter(1.0, 2.0)};
    f.y = {std::numeric_limits<double>::min(), 1e300, -0.0, 3.141592653589793};
    f.vx = {1.0, -1.0, 0.5, 1e-20};
    f.vy = {-9.81, 0.0, 2.0, std::numeric_limits<double>::denorm_min()};
    f.radius = {0.01, 0.012, 0.0125, 0.011};
    f.material = {0, 1, 1, 2};
    f.layer = {0, 0, 3, 7};
    f.package = {0, 1, 2, 0};
    f.body = {-1, -1, 0, 1};
    f.id = {10, 11, 12, (1LL << 40)};
    f.bond_a = {10, 11};
    f.bond_b = {11, 12};
    f.bond_broken = {0, 1};
    f.material_names = {"sand", "clay", "basement"};
    return f;
}

Provenance small_provenance()
{
    Provenance p;
    p.git_revision = "abc123def456-dirty";
    p.kokkos_version = "3.4.1";
    p.kokkos_backend = "Serial";
    p.command_line = "stratadem run scenes/fold.toml --seed 42";
    p.created_utc = "2024-05-01T12:00:00Z";
    p.resolved_config = "[scene]\nname = \"fold\"\nseed = 42\n";
    p.threads = 16;
    p.seed = 18446744073709551615ULL;  // largest uint64: must not go through a signed type
    p.scene_name = "fold";
    return p;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_same(const Frame& a, const Frame& b)
{
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.slip, &b.slip, sizeof(double)), 0);
    EXPECT_EQ(a.label, b.label);
    EXPECT_TRUE(same_bits(a.x, b.x));
    EXPECT_TRUE(same_bits(a.y, b.y));
    EXPECT_TRUE(same_bits(a.vx, b.vx));
    EXPECT_TRUE(same_bits(a.vy, b.vy));
    EXPECT_TRUE(same_bits(a.radius, b.radius));
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.layer, b.layer);
    EXPECT_EQ(a.package, b.package);
    EXPECT_EQ(a.body, b.body);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.bond_a, b.bond_a);
    EXPECT_EQ(a.bond_b, b.bond_b);
    EXPECT_EQ(a.bond_broken, b.bond_broken);
    EXPECT_EQ(a.material_names, b.material_names);
}

//! Runs f, expects std::runtime_error and returns its message.
template <class F> std::string error_of(F f)
{
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no std::runtime_error thrown";
    return {};
}

std::string slurp(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

bool has_temp_files(const fs::path& dir)
{
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(SnapshotIO, RoundTripIsBitExact)
{
    TempDir dir;
    const std::string path = dir.file("snap.h5");
    const Frame f = small_frame();
    write_snapshot(path, f, small_provenance());
    expect_same(read_snapshot(path), f);
}

TEST(SnapshotIO, ZeroBondsAndZeroParticles)
{
    TempDir dir;
    Frame f = small_frame();
    f.bond_a.clear();
    f.bond_b.clear();
    f.bond_broken.clear();
    write_snapshot(dir.file("nobonds.h5"), f, small_provenance());
    expect_same(read_snapshot(dir.file("nobonds.h5")), f);

    Frame empty;  // no particles, no bonds, no materials
    empty.label = "";
    write_snapshot(dir.file("empty.h5"), empty, small_provenance());
    expect_same(read_snapshot(dir.file("empty.h5")), empty);
}

TEST(SnapshotIO, LargeFrameRoundTrip)
{
    TempDir dir;
    Frame f;
    const std::size_t n = 40000;  // more than one chunk
    for (std::size_t i = 0; i < n; ++i) {
        const double s = std::sin(0.001 * static_cast<double>(i));
        f.x.push_back(s);
        f.y.push_back(s * 1e-3 + 1.0 / (1.0 + static_cast<double>(i)));
        f.vx.push_back(-s);
        f.vy.push_back(s * s);
        f.radius.push_back(0.01 + 1e-6 * static_cast<double>(i % 17));
        f.material.push_back(static_cast<int>(i % 3));
        f.layer.push_back(static_cast<int>(i / 1000));
        f.package.push_back(static_cast<int>(i % 3));
        f.body.push_back(i % 101 == 0 ? 0 : -1);
        f.id.push_back(static_cast<std::int64_t>(i));
        if (i > 0) {
            f.bond_a.push_back(static_cast<std::int64_t>(i - 1));
            f.bond_b.push_back(static_cast<std::int64_t>(i));
            f.bond_broken.push_back(i % 7 == 0);
        }
    }
    f.material_names = {"a", "b", "c"};
    write_snapshot(dir.file("big.h5"), f, small_provenance());
    expect_same(read_snapshot(dir.file("big.h5")), f);
}

TEST(SnapshotIO, ProvenanceRoundTrip)
{
    TempDir dir;
    const std::string path = dir.file("snap.h5");
    const Provenance p = small_provenance();
    write_snapshot(path, small_frame(), p);
    const Provenance q = read_provenance(path);
    EXPECT_EQ(q.git_revision, p.git_revision);
    EXPECT_EQ(q.kokkos_version, p.kokkos_version);
    EXPECT_EQ(q.kokkos_backend, p.kokkos_backend);
    EXPECT_EQ(q.command_line, p.command_line);
    EXPECT_EQ(q.created_utc, p.created_utc);
    EXPECT_EQ(q.resolved_config, p.resolved_config);
    EXPECT_EQ(q.threads, p.threads);
    EXPECT_EQ(q.seed, p.seed);
    EXPECT_EQ(q.scene_name, p.scene_name);
}

TEST(SnapshotIO, MakeProvenanceFillsBuildFields)
{
    const Provenance p = make_provenance(7, "fold", "a = 1\nb = 2", "stratadem run x.toml");
    EXPECT_FALSE(p.git_revision.empty());
    EXPECT_TRUE(std::regex_match(p.kokkos_version, std::regex(R"(\d+\.\d+\.\d+)"))) << p.kokkos_version;
    EXPECT_FALSE(p.kokkos_backend.empty());
    EXPECT_GE(p.threads, 1);
    EXPECT_EQ(p.seed, 7u);
    EXPECT_EQ(p.scene_name, "fold");
    EXPECT_TRUE(std::regex_match(p.created_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << p.created_utc;
    const std::string text = provenance_text(p);
    EXPECT_NE(text.find("git_revision: " + p.git_revision + "\n"), std::string::npos) << text;
    EXPECT_NE(text.find("seed: 7\n"), std::string::npos) << text;
    EXPECT_NE(text.find("  a = 1\n  b = 2\n"), std::string::npos) << text;
}

TEST(SnapshotIO, TruncatedFileIsRejected)
{
    TempDir dir;
    const std::string path = dir.file("snap.h5");
    write_snapshot(path, small_frame(), small_provenance());
    const auto size = fs::file_size(path);
    fs::resize_file(path, size / 2);
    const std::string msg = error_of([&] { read_snapshot(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
    EXPECT_NE(error_of([&] { read_provenance(path); }).find(path), std::string::npos);
}

TEST(SnapshotIO, MissingAndForeignFilesAreRejected)
{
    TempDir dir;
    const std::string missing = dir.file("nope.h5");
    std::string msg = error_of([&] { read_snapshot(missing); });
    EXPECT_NE(msg.find(missing), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;

    const std::string text = dir.file("text.h5");
    write_file_atomically(text, "this is not HDF5\n");
    msg = error_of([&] { read_snapshot(text); });
    EXPECT_NE(msg.find("not an HDF5 file"), std::string::npos) << msg;

    const std::string empty = dir.file("empty.h5");
    write_file_atomically(empty, "");
    msg = error_of([&] { read_provenance(empty); });
    EXPECT_NE(msg.find(empty), std::string::npos) << msg;
}

TEST(SnapshotIO, InconsistentFrameIsRejectedAndLeavesNothing)
{
    TempDir dir;
    Frame f = small_frame();
    f.layer.pop_back();
    const std::string msg = error_of([&] { write_snapshot(dir.file("bad.h5"), f, small_provenance()); });
    EXPECT_NE(msg.find("layer"), std::string::npos) << msg;
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(SnapshotIO, AtomicWritesLeaveNoTempFiles)
{
    TempDir dir;
    const std::string snap = dir.file("snap.h5");
    write_snapshot(snap, small_frame(), small_provenance());
    Frame g = small_frame();
    g.step = 2;
    write_snapshot(snap, g, small_provenance());  // replaces the previous file
    EXPECT_EQ(read_snapshot(snap).step, 2);

    const std::string txt = dir.file("notes.txt");
    write_file_atomically(txt, "first");
    write_file_atomically(txt, std::string("second\0with nul", 15));
    EXPECT_EQ(slurp(txt), std::string("second\0with nul", 15));
    EXPECT_FALSE(has_temp_files(dir.path()));

    // A writer of its own temp file (as HDF5 is) commits it with commit_temp.
    const std::string own = dir.file("own.bin");
    const std::string temp = temp_path_for(own);
    EXPECT_EQ(temp, own + ".tmp." + std::to_string(::getpid()));
    std::ofstream(temp) << "payload";
    commit_temp(temp, own);
    EXPECT_EQ(slurp(own), "payload");
    EXPECT_FALSE(has_temp_files(dir.path()));

    // Failures name the path and leave no temp file behind.
    const std::string nodir = dir.file("missing_dir/x.txt");
    const std::string msg = error_of([&] { write_file_atomically(nodir, "x"); });
    EXPECT_NE(msg.find("missing_dir"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
    EXPECT_NE(
        error_of([&] { write_snapshot(dir.file("missing_dir/s.h5"), g, small_provenance()); }).find("missing_dir"),
        std::string::npos);
    EXPECT_NE(error_of([&] { commit_temp(dir.file("no_such_temp"), own); }).find("no_such_temp"), std::string::npos);
    EXPECT_FALSE(has_temp_files(dir.path()));
}

TEST(SnapshotIO, XdmfIsWellFormed)
{
    TempDir dir;
    const std::string xmf = dir.file("run.xmf");
    std::vector<XdmfEntry> snaps(3);
    const double times_s[] = {0.0, 0.1 + 0.2, 12.5}, slips_m[] = {0.0, 250.0, 500.0};
    const std::int64_t particles[] = {4, 4, 5}, bonds[] = {0, 3, 2};
    const char* files[] = {"snap_000000.h5", "snap_000100.h5", "snap_000200.h5"};
    for (int i = 0; i < 3; ++i) snaps[i] = {files[i], times_s[i], slips_m[i], particles[i], bonds[i]};
    write_xdmf(xmf, snaps, false);
    EXPECT_FALSE(has_temp_files(dir.path()));
    const std::string text = slurp(xmf);

    EXPECT_EQ(text.rfind("<?xml", 0), 0u);
    EXPECT_NE(text.find("<Xdmf Version=\"3.0\""), std::string::npos);
    EXPECT_NE(text.find("GridType=\"Collection\" CollectionType=\"Temporal\""), std::string::npos);

    // Loose parse: every opening tag of the element kinds we write has a matching close (or is self-closed).
    for (const char* tag : {"Xdmf", "Domain", "Grid", "Topology", "Geometry", "Attribute", "DataItem"}) {
        const std::regex open("<" + std::string(tag) + "[ >]"), close("</" + std::string(tag) + ">");
        const auto n_open = std::distance(std::sregex_iterator(text.begin(), text.end(), open), {});
        const auto n_close = std::distance(std::sregex_iterator(text.begin(), text.end(), close), {});
        EXPECT_EQ(n_open, n_close) << tag;
    }

    // each time step: a spatial collection of the particles and (when there are bonds) the bonds
    const std::regex uniform(R"re(<Grid Name="([^"]+)" GridType="Uniform">)re");
    std::vector<std::string> names;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), uniform); it != std::sregex_iterator(); ++it)
        names.push_back((*it)[1]);
    EXPECT_EQ(names, (std::vector<std::string>{"particles", "particles", "bonds", "particles", "bonds"}));

    const auto time_values = [](const std::string& t) {
        const std::regex time(R"re(<Time Value="([^"]+)"/>)re");
        std::vector<double> v;
        for (auto it = std::sregex_iterator(t.begin(), t.end(), time); it != std::sregex_iterator(); ++it)
            v.push_back(std::stod((*it)[1]));
        return v;
    };
    EXPECT_EQ(time_values(text), (std::vector<double>{0.0, 0.1 + 0.2, 12.5}));

    EXPECT_NE(text.find("TopologyType=\"Polyvertex\" NodesPerElement=\"1\" NumberOfElements=\"5\""), std::string::npos);
    EXPECT_NE(text.find("<Geometry GeometryType=\"XYZ\">"), std::string::npos);
    EXPECT_NE(text.find("Dimensions=\"5 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
                        "snap_000200.h5:/particles/position</DataItem>"),
              std::string::npos);
    for (const char* attr : {"id", "radius", "layer", "material", "package", "body"})
        EXPECT_NE(text.find("<Attribute Name=\"" + std::string(attr) + "\" AttributeType=\"Scalar\" Center=\"Node\">"),
                  std::string::npos)
            << attr;
    EXPECT_NE(text.find("<Attribute Name=\"slip\" AttributeType=\"Scalar\" Center=\"Grid\">"), std::string::npos);
    EXPECT_NE(text.find("TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"3\""), std::string::npos);
    EXPECT_NE(text.find("Dimensions=\"2 2\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">"
                        "snap_000200.h5:/bonds/vertex</DataItem>"),
              std::string::npos);
    EXPECT_NE(text.find("<Attribute Name=\"broken\" AttributeType=\"Scalar\" Center=\"Cell\">"), std::string::npos);

    // a fault-fold run's time axis is the slip
    write_xdmf(xmf, snaps, true);
    EXPECT_EQ(time_values(slurp(xmf)), (std::vector<double>{0.0, 250.0, 500.0}));

    snaps[1].particles = -1;
    EXPECT_THROW(write_xdmf(xmf, snaps, false), std::runtime_error);
}
