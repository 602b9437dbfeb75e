#pragma once
//! \file run_directory.hpp  The output folder of one run: created only once the scene has been
//! validated and built, filled through atomic writes, so nothing half-written is ever left behind.
#include "core/io/checkpoint_io.hpp"
#include "core/io/provenance.hpp"
#include "core/io/snapshot_io.hpp"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace stratadem {

class RunDirectory {
public:
    //! Refuses (std::runtime_error naming the path) an existing path or an unwritable parent.
    //! The folder is prepared under a temporary name with config.resolved.toml, then renamed.
    RunDirectory(const std::string& path, const std::string& resolved_config);
    //! Reopens the existing run directory `path` to continue its run (`stratadem run --resume`):
    //! log.txt is appended to, and temp files left by a killed writer are removed. Throws
    //! std::runtime_error if another stratadem process holds it (each holds a lock on its log.txt).
    struct Reopen {};
    RunDirectory(const std::string& path, Reopen);
    ~RunDirectory();
    RunDirectory(const RunDirectory&) = delete;
    RunDirectory& operator=(const RunDirectory&) = delete;

    const std::string& path() const { return path_; }
    //! Appends a line to log.txt (flushed at once).
    void log(const std::string& line);
    //! The time axis of snapshots.xdmf and frames.xdmf: the slip (m; fault-fold runs) or the model time (s).
    //! Set before restore() or the first snapshot.
    void set_slip_as_time(bool slip) { slip_as_time_ = slip; }
    //! Writes snapshots/snap_NNNN.h5 atomically and rewrites snapshots.xdmf. Returns the file path.
    std::string write_snapshot(const Frame& frame, const Provenance& prov);
    //! Writes a light frame frames/frame_NNNN.h5 atomically (for metrics between snapshots) and rewrites
    //! frames.xdmf.
    std::string write_frame(const Frame& frame, const Provenance& prov);
    //! Writes a file inside the folder atomically.
    void write_file(const std::string& name, const std::string& text);
    const std::vector<std::string>& snapshot_files() const { return files_; }
    //! Writes checkpoints/ckpt_NNNNNN.h5 atomically (NNNNNN counts up from 0; c gets "dir.*" first) and
    //! then removes all but the newest two. Returns the file path.
    std::string write_checkpoint(Checkpoint& c, const Provenance& prov);
    //! Restores the snapshot, frame and checkpoint counters saved in c, so that the next files continue
    //! the numbering (later files from before a kill are overwritten), and rewrites both XDMF files from
    //! the snapshots and frames the checkpoint counts (read back from their files).
    void restore(const Checkpoint& c);

private:
    std::string path_;
    std::FILE* log_ = nullptr;
    std::vector<std::string> files_;
    int frames_ = 0;
    bool slip_as_time_ = false;
    std::vector<XdmfEntry> snapshot_entries_, frame_entries_;  //!< what the two XDMF files index
    void write_xdmf_files() const;
    int checkpoints_ = 0;  //!< index of the next checkpoint
    void open_log();
};

//! The checkpoints in `run_dir`/checkpoints as (index, path), newest first.
std::vector<std::pair<int, std::string>> checkpoint_files(const std::string& run_dir);

}  // namespace stratadem
