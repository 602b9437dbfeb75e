//! \file python_script.cpp  The plotting scripts: found and run (see python_script.hpp).
#include "experiments/runtime/python_script.hpp"

#include "experiments/runtime/child_process.hpp"
#include "experiments/runtime/exit_status.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <unistd.h>

namespace stratadem {
namespace fs = std::filesystem;
namespace {

//! The running binary's path; "" when unreadable (then only the source tree is searched).
std::string self_binary()
{
    try {
        return current_executable();
    } catch (const std::exception&) {
        return {};
    }
}

}  // namespace

std::string find_script(const std::string& binary, const std::string& name)
{
    std::error_code ec;
    fs::path p = fs::path(binary).parent_path();
    for (int up = 0; up < 8 && !p.empty(); ++up, p = p.parent_path()) {
        const fs::path s = p / "scripts" / name;
        if (fs::is_regular_file(s, ec)) return s.string();
        if (p == p.parent_path()) break;
    }
    // an installed program: PREFIX/bin/stratadem beside PREFIX/share/stratadem/scripts (CMakeLists.txt install)
    const fs::path installed = fs::path(binary).parent_path().parent_path() / "share" / "stratadem" / "scripts" / name;
    if (!binary.empty() && fs::is_regular_file(installed, ec)) return installed.string();
    const std::string here = __FILE__;  // <source>/experiments/runtime/python_script.cpp
    const std::string tail = "experiments/runtime/python_script.cpp";
    if (here.size() > tail.size() && here.compare(here.size() - tail.size(), tail.size(), tail) == 0) {
        const fs::path s = fs::path(here.substr(0, here.size() - tail.size())) / "scripts" / name;
        if (fs::is_regular_file(s, ec)) return s.string();
    }
    return {};
}

bool run_python_script(const std::string& who, const std::string& script_name, const std::vector<std::string>& args,
                       const std::string& log, const std::string& python)
{
    if (::access(python.c_str(), X_OK) != 0) {
        std::fprintf(stderr, "%s: note: %s not found: no figures (scripts/%s draws them)\n", who.c_str(),
                     python.c_str(), script_name.c_str());
        return false;
    }
    const std::string script = find_script(self_binary(), script_name);
    if (script.empty()) {
        std::fprintf(stderr, "%s: note: scripts/%s not found: no figures\n", who.c_str(), script_name.c_str());
        return false;
    }
    std::vector<std::string> argv{python, script};
    argv.insert(argv.end(), args.begin(), args.end());
    int status = kNoChildStatus;
    try {
        status = wait_child(start_child(argv, {log, true, {"MPLBACKEND=Agg"}}));
    } catch (const std::exception&) {  // reported below as a failed script
    }
    const bool ok = status_is(status, ExitStatus::done);
    if (!ok)
        std::fprintf(stderr, "%s: warning: %s failed: no figures; see %s\n", who.c_str(), script.c_str(), log.c_str());
    return ok;
}

}  // namespace stratadem
