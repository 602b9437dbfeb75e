//! \file track_file.cpp  The track analyses' JSON files (track_file.hpp).
#include "repro/track_file.hpp"

#include "core/io/atomic_file.hpp"

#include <filesystem>

namespace fs = std::filesystem;
using nlohmann::json;

namespace stratadem {

json track_file_geometry(const RunGeometry& g)
{
    return {{"width_m", g.width_m},
            {"height_m", g.height_m},
            {"tip_x_m", g.canonical_tip_x_m},
            {"dip_deg", g.dip_deg},
            {"x_frame", g.x_frame}};
}

std::string write_track_file(const std::string& run_dir, const std::string& out_dir, const char* name, const json& doc)
{
    const fs::path dir = out_dir.empty() ? fs::path(run_dir) : fs::path(out_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create '" + dir.string() + "': " + ec.message());
    const std::string path = (dir / name).string();
    write_file_atomically(path, doc.dump(1) + "\n");
    return path;
}

const json& track_file_snapshots(const json& j, const char* format, const char* what)
{
    if (!j.is_object() || j.value("format", std::string()) != format)
        throw std::invalid_argument(std::string("not ") + what + ": no \"format\": \"" + format + "\"");
    const auto snaps = j.find("snapshots");
    if (snaps == j.end() || !snaps->is_array())
        throw std::invalid_argument(std::string("not ") + what + ": no array \"snapshots\"");
    return *snaps;
}

}  // namespace stratadem
