#pragma once
//! \file atomic_file.hpp  Crash-safe file output: a file appears under its final name complete or not at all.
//! The data goes to a temporary file in the same directory, is fsync'ed, renamed over the final name
//! (atomic on POSIX file systems) and the directory is fsync'ed so the rename itself survives a crash.
#include <string>

namespace stratadem {

//! Writes `bytes` to `path` atomically (temp file `path + ".tmp.<pid>"`, fsync, rename, fsync directory).
//! An existing file at `path` is replaced. Throws std::runtime_error naming the path and strerror;
//! on failure the temp file is removed and any previous file at `path` is left untouched.
void write_file_atomically(const std::string& path, const std::string& bytes);

//! The temporary name a writer that creates its own file (e.g. HDF5) should write to before commit_temp():
//! `final_path + ".tmp.<pid>"`, in the same directory so that the rename stays on one file system.
std::string temp_path_for(const std::string& final_path);

//! Makes a finished, closed temp file durable and moves it to `final_path`: fsync the temp file, rename it
//! over `final_path`, fsync the directory. Throws std::runtime_error naming the path and strerror; on
//! failure the temp file is removed.
void commit_temp(const std::string& temp, const std::string& final_path);

}  // namespace stratadem
