#pragma once
// Helpers shared by the scene tests (tests/scenes/): temporary directories (temp_dir.hpp), running the
// stratadem binary, minimal fault-fold scene text and small-scene overrides, the pregrowth cover of a
// built fault-fold scene, and bitwise comparison of snapshot frames.
#include "core/geometry/packing.hpp"
#include "core/io/snapshot_io.hpp"
#include "core/io/text_file.hpp"
#include "experiments/scenes/scene_builder.hpp"
#include "kernels/state.hpp"
#include "tests/support/temp_dir.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace stratadem::testing {

//! Single-quotes a word for /bin/sh.
inline std::string shell_quote(const std::string& s)
{
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

//! Runs the stratadem binary with these arguments (each quoted), stdout and stderr appended to
//! `log` (or discarded when empty). Returns the exit status, or -1 if it did not exit normally.
inline int run_stratadem(const std::vector<std::string>& args, const std::string& log = "")
{
    std::string cmd = shell_quote(STRATADEM_BINARY);
    for (const auto& a : args) cmd += " " + shell_quote(a);
    cmd += log.empty() ? " >/dev/null 2>&1" : " >>" + shell_quote(log) + " 2>&1";
    const int status = std::system(cmd.c_str());
    if (status == -1 || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
}

using stratadem::read_text_file;  // the whole content of a file ("" when it cannot be read)

inline bool contains(const std::string& text, const std::string& what)
{
    return text.find(what) != std::string::npos;
}

//! Runs the stratadem binary with these arguments; returns its exit status and its stdout + stderr
//! (captured in `log`, which is replaced).
inline std::pair<int, std::string> run_stratadem_capture(const std::vector<std::string>& args, const std::string& log)
{
    std::filesystem::remove(log);
    const int status = run_stratadem(args, log);
    return {status, read_text_file(log)};
}

//! `--set` overrides that shrink a fault-fold scene to a coarse 1500 x 800 m section slipping 8 m: a few
//! hundred elements, a few seconds of wall time.
inline const std::vector<std::string>& small_fault_fold_overrides()
{
    static const std::vector<std::string> overrides{
        "fault_fold.resolution=coarse", "fault_fold.width=1500",      "fault_fold.height=800",
        "fault_fold.settle_time=10",    "fault_fold.slip=8",          "fault_fold.tip_x=750",
        "fault_fold.frame_every=4",     "fault_fold.snapshot_every=4"};
    return overrides;
}

//! Path of a file in the source tree.
inline std::string source_path(const std::string& relative)
{
    return (std::filesystem::path(STRATADEM_SOURCE_DIR) / relative).string();
}

//! Minimal fault-fold scene: one cover material (flexural slip), no growth strata.
inline std::string small_fault_fold_toml(double width, double height, const std::string& resolution, std::uint64_t seed)
{
    std::ostringstream os;
    os.precision(17);
    os << "[scene]\nname = \"pack_test\"\nseed = " << seed << "\n"
       << "[[material]]\nname = \"cover\"\nkn = 2.0e9\nbond = \"within_layer\"\n"
       << "[fault_fold]\nresolution = \"" << resolution << "\"\ncover = \"cover\"\ngrowth = \"none\"\n"
       << "width = " << width << "\nheight = " << height << "\n";
    return os.str();
}

//! The free (cover) particles of a built scene as discs, in id order (the engine may reorder slots).
inline std::vector<Disc> cover_discs(const Engine& engine)
{
    const HostState h = to_host(engine.state());
    std::vector<int> order;
    for (int i = 0; i < h.n; ++i)
        if (h.body(i) < 0) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return h.id(a) < h.id(b); });
    std::vector<Disc> out;
    for (int i : order) out.push_back({h.x(i, 0), h.x(i, 1), h.radius(i)});
    return out;
}

//! Every disc of a built scene (cover and basement), in id order.
inline std::vector<Disc> all_discs(const Engine& engine)
{
    const HostState h = to_host(engine.state());
    std::vector<int> order(h.n);
    for (int i = 0; i < h.n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return h.id(a) < h.id(b); });
    std::vector<Disc> out;
    for (int i : order) out.push_back({h.x(i, 0), h.x(i, 1), h.radius(i)});
    return out;
}

//! True when the two disc lists are identical bit for bit.
inline bool same_bits(const std::vector<Disc>& a, const std::vector<Disc>& b)
{
    if (a.size() != b.size()) return false;
    return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Disc)) == 0;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b)
{
    if (a.size() != b.size()) return false;
    return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

//! Names of the per-particle and per-bond arrays of two frames that differ bitwise (empty: identical).
inline std::vector<std::string> differing_arrays(const Frame& a, const Frame& b)
{
    std::vector<std::string> out;
    auto check = [&](bool same, const char* name) {
        if (!same) out.push_back(name);
    };
    check(same_bits(a.x, b.x), "x");
    check(same_bits(a.y, b.y), "y");
    check(same_bits(a.vx, b.vx), "vx");
    check(same_bits(a.vy, b.vy), "vy");
    check(same_bits(a.radius, b.radius), "radius");
    check(same_bits(a.material, b.material), "material");
    check(same_bits(a.layer, b.layer), "layer");
    check(same_bits(a.package, b.package), "package");
    check(same_bits(a.body, b.body), "body");
    check(same_bits(a.id, b.id), "id");
    check(same_bits(a.bond_a, b.bond_a), "bond_a");
    check(same_bits(a.bond_b, b.bond_b), "bond_b");
    check(same_bits(a.bond_broken, b.bond_broken), "bond_broken");
    check(a.step == b.step, "step");
    check(std::memcmp(&a.time, &b.time, sizeof(double)) == 0, "time");
    check(std::memcmp(&a.slip, &b.slip, sizeof(double)) == 0, "slip");
    return out;
}

//! Files in `dir` whose names end with `suffix`, sorted.
inline std::vector<std::string> files_with_suffix(const std::string& dir, const std::string& suffix)
{
    std::vector<std::string> out;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file() && name.size() >= suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
            out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace stratadem::testing
