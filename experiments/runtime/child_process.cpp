//! \file child_process.cpp  The one process spawner (see child_process.hpp).
#include "experiments/runtime/child_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace stratadem {
namespace {

constexpr const char* kParentPid = "STRATADEM_PARENT_PID";

//! "NAME=..." has the name of "NAME=value" (or is NAME itself).
bool same_name(const std::string& entry, const std::string& name_value)
{
    const std::size_t eq = name_value.find('=');
    const std::string name = name_value.substr(0, eq);
    return entry.compare(0, name.size(), name) == 0 && (entry.size() == name.size() || entry[name.size()] == '=');
}

//! This process's environment, with `extra` added (replacing variables of the same name); a parent pid of
//! an earlier spawner is never passed on.
std::vector<std::string> child_environment(const SpawnOptions& o)
{
    std::vector<std::string> extra = o.env;
    if (o.die_with_parent) extra.push_back(std::string(kParentPid) + "=" + std::to_string(::getpid()));
    std::vector<std::string> env;
    for (char** e = environ; e && *e; ++e) {
        const std::string entry = *e;
        bool replaced = same_name(entry, kParentPid);
        for (const auto& x : extra) replaced = replaced || same_name(entry, x);
        if (!replaced) env.push_back(entry);
    }
    env.insert(env.end(), extra.begin(), extra.end());
    return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings)
{
    std::vector<char*> p;
    for (auto& s : strings) p.push_back(s.data());
    p.push_back(nullptr);
    return p;
}

int decode(int st)
{
    if (WIFEXITED(st)) return WEXITSTATUS(st);
    if (WIFSIGNALED(st)) return -WTERMSIG(st);
    return kNoChildStatus;
}

}  // namespace

pid_t start_child(const std::vector<std::string>& args, const SpawnOptions& o)
{
    std::vector<std::string> arg_strings = args, env = child_environment(o);
    std::vector<char*> argv = pointers(arg_strings), envp = pointers(env);
    // opened here, not by a file action, so that an unusable log is named as such
    const int out = ::open(o.log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (o.append ? O_APPEND : O_TRUNC), 0644);
    if (out < 0) throw std::runtime_error("cannot open '" + o.log + "': " + std::strerror(errno));
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_addopen(&io, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&io, out, 1);
    posix_spawn_file_actions_adddup2(&io, out, 2);
    pid_t pid = -1;
    const int rc = ::posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&io);
    ::close(out);
    if (rc != 0) throw std::runtime_error("cannot start '" + args[0] + "': " + std::strerror(rc));
    return pid;
}

std::optional<int> poll_child(pid_t pid)
{
    int st = 0;
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
    return r < 0 ? kNoChildStatus : decode(st);
}

int wait_child(pid_t pid)
{
    int st = 0;
    pid_t r;
    while ((r = ::waitpid(pid, &st, 0)) < 0 && errno == EINTR) {
    }
    return r < 0 ? kNoChildStatus : decode(st);
}

int kill_child(pid_t pid)
{
    ::kill(pid, SIGKILL);
    return wait_child(pid);
}

std::string describe_status(int s)
{
    return s >= 0 ? "exit status " + std::to_string(s) : "killed by signal " + std::to_string(-s);
}

ChildOutcome run_child(const std::vector<std::string>& args, const std::string& log, double limit_s)
{
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = start_child(args, {log});
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    ChildOutcome out;
    for (;;) {
        if (const auto s = poll_child(pid)) {
            out.status = *s;
            break;
        }
        if (elapsed() > limit_s) {
            out.status = kill_child(pid);
            out.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    out.wall_s = elapsed();
    return out;
}

std::string current_executable()
{
    char buf[4096];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) throw std::runtime_error(std::string("cannot read /proc/self/exe: ") + std::strerror(errno));
    return std::string(buf, static_cast<std::size_t>(n));
}

void die_with_parent_if_asked()
{
    const char* v = std::getenv(kParentPid);
    if (!v || !*v) return;
    const pid_t parent = static_cast<pid_t>(std::atol(v));
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    // the parent died before the line above (a wrapper script in between that did not exec is no reason)
    if (::getppid() != parent && ::kill(parent, 0) != 0 && errno == ESRCH) ::_exit(127);
}

}  // namespace stratadem
