//! \file run_files.cpp  A fault-fold run directory's scene and entries (run_files.hpp).
#include "repro/run_files.hpp"

#include "core/scene/scene_reader.hpp"
#include "repro/horizons.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

namespace fs = std::filesystem;

namespace stratadem {
namespace {

//! The regular files PREFIX*.h5 of `dir`, sorted; none when `dir` cannot be read.
std::vector<fs::path> files_in(const fs::path& dir, const std::string& prefix)
{
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file(ec) && name.rfind(prefix, 0) == 0 && e.path().extension() == ".h5")
            out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

RunFiles list_run_files(const fs::path& run_dir)
{
    RunFiles files{files_in(run_dir / "snapshots", "snap_"), files_in(run_dir / "frames", "frame_")};
    if (files.snapshots.empty() && files.frames.empty())
        throw AnalysisInputError(
            "no frames (frames/frame_NNNN.h5) or snapshots (snapshots/snap_NNNN.h5) in run directory '" +
            run_dir.string() + "'");
    return files;
}

SceneSpec read_run_scene(const fs::path& run_dir)
{
    const fs::path config = run_dir / "config.resolved.toml";
    std::ifstream in(config);
    if (!in) throw AnalysisInputError("cannot read '" + config.string() + "' (the run's resolved configuration)");
    std::stringstream text;
    text << in.rdbuf();
    SceneSpec spec;
    try {
        spec = parse_scene(text.str(), config.string());
    } catch (const std::exception& err) {
        throw AnalysisInputError(err.what());
    }
    if (!spec.fault_fold.enabled)
        throw AnalysisInputError("'" + config.string() +
                                 "' has no [fault_fold] table: the analysis needs a fault-fold run");
    return spec;
}

std::optional<RunEntry> EntriesBySlip::next()
{
    while (true) {
        if (!snap_ && next_snap_ < files_.snapshots.size()) snap_ = read(files_.snapshots[next_snap_++], true);
        if (!frame_ && next_frame_ < files_.frames.size()) frame_ = read(files_.frames[next_frame_++], false);
        if (!snap_ && !frame_) return std::nullopt;
        if (snap_ && frame_ && std::fabs(snap_->frame.slip - frame_->frame.slip) < 1e-3) {
            frame_.reset();  // the snapshot stands for the frame at the same slip
            continue;
        }
        std::optional<RunEntry>& first = snap_ && (!frame_ || snap_->frame.slip <= frame_->frame.slip) ? snap_ : frame_;
        std::optional<RunEntry> cur = std::move(first);
        first.reset();
        return cur;
    }
}

RunEntry EntriesBySlip::read(const fs::path& p, bool snapshot) const
{
    RunEntry s;
    s.path = p;
    s.snapshot = snapshot;
    const std::string stem = p.stem().string();
    s.index = std::atoi(stem.substr(stem.find('_') + 1).c_str());
    s.frame = read_snapshot(p.string());
    if (!ff_.hanging_wall_right) mirror_frame_x(s.frame, 0.5 * ff_.width);
    return s;
}

const RunEntry* entry_about_before(const std::deque<RunEntry>& history, double slip, double window)
{
    const RunEntry* base = nullptr;
    for (const RunEntry& h : history) {
        const double ds = slip - h.frame.slip;
        if (ds >= 0.5 * window - 1e-6 && ds <= 1.5 * window + 1e-6 &&
            (!base || std::fabs(ds - window) < std::fabs(slip - base->frame.slip - window)))
            base = &h;
    }
    return base;
}

}  // namespace stratadem
