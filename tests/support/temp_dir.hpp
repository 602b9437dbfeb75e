#pragma once
// A fresh, empty directory under the system's temporary directory, made by mkdtemp (unique even when
// test binaries run in parallel) and removed with everything in it when it goes out of scope.
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace stratadem::testing {

class TempDir {
public:
    explicit TempDir(const std::string& stem = "stratadem-test")
    {
        const std::string templ = (std::filesystem::temp_directory_path() / (stem + "-XXXXXX")).string();
        std::vector<char> buf(templ.begin(), templ.end());
        buf.push_back('\0');
        if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed for " + templ);
        path_ = std::filesystem::path(buf.data());
    }
    ~TempDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }
    //! The path of `name` (which may hold subdirectories) inside this directory.
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string operator/(const std::string& name) const { return file(name); }
    //! The names of the entries directly inside this directory.
    std::set<std::string> names() const
    {
        std::set<std::string> out;
        for (const auto& e : std::filesystem::directory_iterator(path_)) out.insert(e.path().filename().string());
        return out;
    }

private:
    std::filesystem::path path_;
};

}  // namespace stratadem::testing
