#include "experiments/app/run_directory.hpp"

#include "core/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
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
        throw std::runtime_error("output directory parent '" + parent.string() + "' is not writable: " +
                                 std::strerror(errno));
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
    log_ = std::fopen((fs::path(path) / "log.txt").c_str(), "a");
    if (!log_) throw std::runtime_error("cannot open '" + path + "/log.txt': " + std::strerror(errno));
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

std::string RunDirectory::write_snapshot(const Frame& frame, const Provenance& prov)
{
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/snap_%04zu.h5", files_.size());
    const std::string file = (fs::path(path_) / name).string();
    stratadem::write_snapshot(file, frame, prov);
    files_.push_back(file);
    xdmf_entries_.emplace_back(name, frame.time);
    counts_.push_back(static_cast<std::int64_t>(frame.x.size()));
    write_xdmf((fs::path(path_) / "snapshots.xdmf").string(), xdmf_entries_, counts_);
    return file;
}

std::string RunDirectory::write_frame(const Frame& frame, const Provenance& prov)
{
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%04d.h5", frames_++);
    const fs::path file = fs::path(path_) / name;
    fs::create_directories(file.parent_path());
    stratadem::write_snapshot(file.string(), frame, prov);
    return file.string();
}

void RunDirectory::write_file(const std::string& name, const std::string& text)
{
    write_file_atomically((fs::path(path_) / name).string(), text);
}

} // namespace stratadem
