#include "experiments/runtime/run_directory.hpp"

#include "core/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace stratadem {

RunDirectory::RunDirectory(const std::string& path, const std::string& resolved_config) : path_(path)
{
    std::error_code ec;
    if (fs::exists(path, ec))
        throw std::runtime_error("output directory '" + path + "' already exists: choose another --out or remove it");
    const fs::path parent = fs::absolute(path).parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw std::runtime_error("cannot create the parent of output directory '" + path + "': " + ec.message());
    if (::access(parent.c_str(), W_OK) != 0)
        throw std::runtime_error("output directory parent '" + parent.string() +
                                 "' is not writable: " + std::strerror(errno));
    // build under a temporary name, then rename: a failure here leaves no run directory
    const std::string staging = path + ".partial." + std::to_string(::getpid());
    fs::create_directories(fs::path(staging) / "snapshots", ec);
    if (ec) throw std::runtime_error("cannot create '" + staging + "': " + ec.message());
    try {
        write_file_atomically((fs::path(staging) / "config.resolved.toml").string(), resolved_config);
        fs::rename(staging, path);
    } catch (...) {
        fs::remove_all(staging, ec);
        throw;
    }
    open_log();
}

RunDirectory::RunDirectory(const std::string& path, Reopen) : path_(path)
{
    std::error_code ec;
    if (!fs::is_directory(path, ec)) throw std::runtime_error("'" + path + "' is not a directory");
    if (!fs::is_regular_file(fs::path(path) / "config.resolved.toml", ec))
        throw std::runtime_error("'" + path + "' is not a run directory (no config.resolved.toml)");
    open_log();
    // what a killed writer left half-written (nobody else writes here: we hold the lock)
    for (const char* sub : {"", "snapshots", "frames", "checkpoints"})
        for (const auto& e : fs::directory_iterator(fs::path(path) / sub, ec))
            if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
}

void RunDirectory::open_log()
{
    log_ = std::fopen((fs::path(path_) / "log.txt").c_str(), "ae");
    if (!log_) throw std::runtime_error("cannot open '" + path_ + "/log.txt': " + std::strerror(errno));
    // the lock tells a --resume that this run is still going (the kernel drops it when we die)
    // (a file system without locks, ENOLCK, just goes without)
    if (::flock(::fileno(log_), LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
        std::fclose(log_);
        log_ = nullptr;
        throw std::runtime_error("run directory '" + path_ + "' is in use by another stratadem process");
    }
}

RunDirectory::~RunDirectory()
{
    if (log_) std::fclose(log_);
}

void RunDirectory::log(const std::string& line)
{
    std::fprintf(log_, "%s\n", line.c_str());
    std::fflush(log_);
}

namespace {
//! The XdmfEntry of a frame as it was just written under `name`.
XdmfEntry entry_of(const Frame& f, const std::string& name)
{
    XdmfEntry e;
    e.file = name;
    e.time = f.time;
    e.slip = f.slip;
    e.particles = static_cast<std::int64_t>(f.x.size());
    e.bonds = static_cast<std::int64_t>(f.bond_a.size());
    return e;
}
}  // namespace

void RunDirectory::write_xdmf_files() const
{
    write_xdmf((fs::path(path_) / "snapshots.xdmf").string(), snapshot_entries_, slip_as_time_);
    if (!frame_entries_.empty()) write_xdmf((fs::path(path_) / "frames.xdmf").string(), frame_entries_, slip_as_time_);
}

std::string RunDirectory::write_snapshot(const Frame& frame, const Provenance& prov)
{
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/snap_%04zu.h5", files_.size());
    const std::string file = (fs::path(path_) / name).string();
    stratadem::write_snapshot(file, frame, prov);
    files_.push_back(file);
    snapshot_entries_.push_back(entry_of(frame, name));
    write_xdmf_files();
    return file;
}

std::string RunDirectory::write_frame(const Frame& frame, const Provenance& prov)
{
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%04d.h5", frames_++);
    const fs::path file = fs::path(path_) / name;
    fs::create_directories(file.parent_path());
    stratadem::write_snapshot(file.string(), frame, prov);
    frame_entries_.push_back(entry_of(frame, name));
    write_xdmf_files();
    return file.string();
}

std::string RunDirectory::write_checkpoint(Checkpoint& c, const Provenance& prov)
{
    std::vector<std::string> names;
    std::vector<double> times;
    std::vector<std::int64_t> counts;
    for (const XdmfEntry& e : snapshot_entries_) {
        names.push_back(e.file);
        times.push_back(e.time);
        counts.push_back(e.particles);
    }
    c.put("dir.snapshot_names", [&] {
        std::string all;  // one name a line (names have no newlines: snapshots/snap_NNNN.h5)
        for (const auto& n : names) all += n + "\n";
        return all;
    }());
    c.f64["dir.snapshot_times"] = times;
    c.i64["dir.snapshot_counts"] = counts;
    c.put("dir.frames", frames_);
    c.put("dir.checkpoint_index", checkpoints_);
    char name[64];
    std::snprintf(name, sizeof name, "checkpoints/ckpt_%06d.h5", checkpoints_);
    const fs::path file = fs::path(path_) / name;
    fs::create_directories(file.parent_path());
    stratadem::write_checkpoint(file.string(), c, prov);
    // keep the newest two: the one just written and the one before it
    for (const auto& [index, old] : checkpoint_files(path_))
        if (index <= checkpoints_ - 2) fs::remove(old);
    ++checkpoints_;
    return file.string();
}

void RunDirectory::restore(const Checkpoint& c)
{
    const std::string& all = c.str("dir.snapshot_names");
    const std::vector<double>& times = c.f64s("dir.snapshot_times");
    std::vector<std::string> names;
    std::size_t start = 0;
    for (std::size_t end; (end = all.find('\n', start)) != std::string::npos; start = end + 1)
        names.push_back(all.substr(start, end - start));
    if (names.size() != times.size() || c.i64s("dir.snapshot_counts").size() != times.size())
        throw std::runtime_error("checkpoint '" + c.source + "': the snapshot list is inconsistent");
    frames_ = c.int32("dir.frames");
    checkpoints_ = c.int32("dir.checkpoint_index") + 1;
    // the XDMF entries from the files themselves: each was complete before the checkpoint was written
    files_.clear();
    snapshot_entries_.clear();
    frame_entries_.clear();
    for (const std::string& name : names) {
        files_.push_back((fs::path(path_) / name).string());
        snapshot_entries_.push_back(xdmf_entry_of(files_.back(), name));
    }
    for (int k = 0; k < frames_; ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "frames/frame_%04d.h5", k);
        frame_entries_.push_back(xdmf_entry_of((fs::path(path_) / name).string(), name));
    }
    write_xdmf_files();
}

std::vector<std::pair<int, std::string>> checkpoint_files(const std::string& run_dir)
{
    std::vector<std::pair<int, std::string>> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(run_dir) / "checkpoints", ec)) {
        // exactly ckpt_<digits>.h5 (not the temp files ckpt_NNNNNN.h5.tmp.<pid>)
        const std::string n = e.path().filename().string();
        const std::size_t digits = n.size() - std::min(n.size(), std::size_t{8});  // "ckpt_" + ".h5"
        if (n.rfind("ckpt_", 0) != 0 || n.compare(n.size() - 3, 3, ".h5") != 0 || digits == 0 || digits > 9) continue;
        const std::string number = n.substr(5, digits);
        if (number.find_first_not_of("0123456789") == std::string::npos)
            out.emplace_back(std::stoi(number), e.path().string());
    }
    std::sort(out.begin(), out.end(), std::greater<>());
    return out;
}

void RunDirectory::write_file(const std::string& name, const std::string& text)
{
    write_file_atomically((fs::path(path_) / name).string(), text);
}

}  // namespace stratadem
