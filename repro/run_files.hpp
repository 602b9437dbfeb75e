#pragma once
//! \file run_files.hpp  A fault-fold run directory as the analyses read it: its resolved scene, and its
//! snapshots (snapshots/snap_NNNN.h5) and light frames (frames/frame_NNNN.h5) one at a time in order of slip,
//! in the canonical frame (hanging wall on the right). Host only; used by `stratadem analyse`
//! (repro/run_analysis.hpp) and `stratadem interface-slip` (repro/interface_slip_run.hpp).
#include "core/io/snapshot_io.hpp"
#include "core/spec/scene_spec.hpp"

#include <deque>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {

//! An input an analysis cannot use: no frames or snapshots, a missing or unusable config.resolved.toml,
//! not a fault-fold run, an unreadable frame (the command's bad_input).
struct AnalysisInputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

//! The snapshot and frame files of a run, each sorted by name.
struct RunFiles {
    std::vector<std::filesystem::path> snapshots, frames;
};

//! The files of `run_dir`; throws AnalysisInputError when it has neither snapshots nor frames.
RunFiles list_run_files(const std::filesystem::path& run_dir);

//! The run's scene from its config.resolved.toml, which must have a [fault_fold] table; throws
//! AnalysisInputError naming the file otherwise.
SceneSpec read_run_scene(const std::filesystem::path& run_dir);

//! A snapshot or frame of the run, read and in the canonical frame.
struct RunEntry {
    std::filesystem::path path;
    bool snapshot = false;
    int index = 0;  //!< NNNN of the file
    Frame frame;
};

//! The run's snapshots and frames, read one at a time in order of slip (a snapshot first at equal slip); a
//! frame within 1 mm of slip of a snapshot is skipped: the snapshot stands for it. A file that cannot be read
//! throws std::runtime_error naming it (read_snapshot).
class EntriesBySlip {
public:
    EntriesBySlip(const RunFiles& files, const FaultFoldSpec& fault_fold) : files_(files), ff_(fault_fold) {}

    //! The next entry; none after the last.
    std::optional<RunEntry> next();

private:
    //! The file `p`, mirrored when the hanging wall is on the left.
    RunEntry read(const std::filesystem::path& p, bool snapshot) const;

    const RunFiles& files_;
    const FaultFoldSpec& ff_;
    std::size_t next_snap_ = 0, next_frame_ = 0;
    std::optional<RunEntry> snap_, frame_;  //!< read, not yet returned
};

//! The entry of `history` whose slip is nearest `window` m below `slip`, within half a window either way; none
//! if none: the start of an incremental strain over about `window` m of slip.
const RunEntry* entry_about_before(const std::deque<RunEntry>& history, double slip, double window);

}  // namespace stratadem
