//! \file atomic_file.cpp  POSIX implementation of write-temp, fsync, rename, fsync-directory.
#include "core/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace stratadem {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err)
{
    throw std::runtime_error(what + " '" + path + "': " + std::strerror(err));
}

//! Directory part of a path ("." for a bare file name, "/" for a file in the root).
std::string directory_of(const std::string& path)
{
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

//! Closes fd, reporting (not throwing) its error: returns 0 or errno.
int close_fd(int fd)
{
    return ::close(fd) == 0 ? 0 : errno;
}

//! fsync of an existing file or directory by name. Directories that cannot be synced (EINVAL) are accepted.
void fsync_path(const std::string& path, bool directory)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
    if (fd < 0) fail(directory ? "cannot open directory" : "cannot open", path, errno);
    int err = ::fsync(fd) == 0 ? 0 : errno;
    if (directory && err == EINVAL) err = 0;
    const int cerr = close_fd(fd);
    if (err == 0) err = cerr;
    if (err != 0) fail("cannot fsync", path, err);
}

//! rename + fsync of the directory; the temp file is removed when the rename fails.
void rename_and_sync_dir(const std::string& temp, const std::string& final_path)
{
    if (::rename(temp.c_str(), final_path.c_str()) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        fail("cannot rename '" + temp + "' to", final_path, err);
    }
    fsync_path(directory_of(final_path), true);
}

}  // namespace

std::string temp_path_for(const std::string& final_path)
{
    return final_path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void commit_temp(const std::string& temp, const std::string& final_path)
{
    try {
        fsync_path(temp, false);
    } catch (...) {
        ::unlink(temp.c_str());
        throw;
    }
    rename_and_sync_dir(temp, final_path);
}

void write_file_atomically(const std::string& path, const std::string& bytes)
{
    const std::string temp = temp_path_for(path);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail("cannot create", temp, errno);

    int err = 0;
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0 && err == 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno != EINTR) err = errno;
            continue;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    const char* what = "cannot write";
    if (err == 0 && ::fsync(fd) != 0) {
        err = errno;
        what = "cannot fsync";
    }
    const int cerr = close_fd(fd);
    if (err == 0 && cerr != 0) {
        err = cerr;
        what = "cannot close";
    }
    if (err != 0) {
        ::unlink(temp.c_str());
        fail(what, temp, err);
    }
    rename_and_sync_dir(temp, path);
}

}  // namespace stratadem
