//! \file provenance.cpp  make_provenance() and provenance_text().
#include "core/io/provenance.hpp"

#include <Kokkos_Core.hpp>

#if __has_include("stratadem_revision.hpp")
#include "stratadem_revision.hpp"
#endif
#ifndef STRATADEM_GIT_REVISION
#define STRATADEM_GIT_REVISION "unknown"
#endif

#include <ctime>
#include <sstream>
#include <stdexcept>

namespace stratadem {
namespace {

//! KOKKOS_VERSION is major*10000 + minor*100 + patch in Kokkos 3.x and 4.x.
std::string kokkos_version_string(int v)
{
    return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

std::string utc_now_iso8601()
{
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

}  // namespace

Provenance make_provenance(std::uint64_t seed, const std::string& scene_name, const std::string& resolved_config,
                           const std::string& command_line)
{
    if (!Kokkos::is_initialized())
        throw std::runtime_error("make_provenance: Kokkos is not initialized (call it after Kokkos::initialize)");
    Provenance p;
    p.git_revision = STRATADEM_GIT_REVISION;
    p.kokkos_version = kokkos_version_string(KOKKOS_VERSION);
    p.kokkos_backend = Kokkos::DefaultExecutionSpace::name();
    p.threads = static_cast<int>(Kokkos::DefaultExecutionSpace().concurrency());
    p.command_line = command_line;
    p.created_utc = utc_now_iso8601();
    p.resolved_config = resolved_config;
    p.seed = seed;
    p.scene_name = scene_name;
    return p;
}

std::string provenance_text(const Provenance& p)
{
    std::ostringstream out;
    out << "scene: " << p.scene_name << '\n'
        << "seed: " << p.seed << '\n'
        << "git_revision: " << p.git_revision << '\n'
        << "kokkos_version: " << p.kokkos_version << '\n'
        << "kokkos_backend: " << p.kokkos_backend << '\n'
        << "threads: " << p.threads << '\n'
        << "created_utc: " << p.created_utc << '\n'
        << "command_line: " << p.command_line << '\n';
    if (p.resolved_config.empty()) {
        out << "resolved_config: (none)\n";
    } else {
        out << "resolved_config:\n";
        std::istringstream lines(p.resolved_config);
        for (std::string line; std::getline(lines, line);) out << "  " << line << '\n';
    }
    return out.str();
}

}  // namespace stratadem
