#include "experiments/runtime/python_script.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace stratadem {
namespace fs = std::filesystem;

std::string find_script(const std::string& binary, const std::string& name)
{
    std::error_code ec;
    fs::path p = fs::path(binary).parent_path();
    for (int up = 0; up < 8 && !p.empty(); ++up, p = p.parent_path()) {
        const fs::path s = p / "scripts" / name;
        if (fs::is_regular_file(s, ec)) return s.string();
        if (p == p.parent_path()) break;
    }
    const std::string here = __FILE__;  // <source>/experiments/runtime/python_script.cpp
    const std::string tail = "experiments/runtime/python_script.cpp";
    if (here.size() > tail.size() && here.compare(here.size() - tail.size(), tail.size(), tail) == 0) {
        const fs::path s = fs::path(here.substr(0, here.size() - tail.size())) / "scripts" / name;
        if (fs::is_regular_file(s, ec)) return s.string();
    }
    return {};
}

std::string self_binary()
{
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : p.string();
}

bool run_python_script(const std::string& who, const std::string& script_name, const std::vector<std::string>& args,
                       const std::string& log, const std::string& python)
{
    if (::access(python.c_str(), X_OK) != 0) {
        std::fprintf(stderr, "%s: note: %s not found: no figures (scripts/%s draws them)\n", who.c_str(), python.c_str(),
                     script_name.c_str());
        return false;
    }
    const std::string script = find_script(self_binary(), script_name);
    if (script.empty()) {
        std::fprintf(stderr, "%s: note: scripts/%s not found: no figures\n", who.c_str(), script_name.c_str());
        return false;
    }
    std::vector<std::string> argv_s{python, script};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
            ::dup2(fd, 1);
            ::dup2(fd, 2);
        }
        ::setenv("MPLBACKEND", "Agg", 1);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
    const bool ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    if (!ok) std::fprintf(stderr, "%s: warning: %s failed: no figures; see %s\n", who.c_str(), script.c_str(), log.c_str());
    return ok;
}

} // namespace stratadem
