#pragma once
// Helpers shared by the input tests (scene reader, include, particle file, bad input): the message of
// a ConfigError, and a temporary folder named after the running test.
#include "core/spec/config_error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace stratadem::testing {

//! The message of the ConfigError that `f` throws ("" if it throws none).
template <class F> std::string error_of(F&& f)
{
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

//! A fresh folder under the temporary directory, named `stem` + the running test, removed at the end.
struct TestFolder {
    std::filesystem::path path;
    explicit TestFolder(const std::string& stem = "stratadem_input_")
    {
        path = std::filesystem::temp_directory_path() /
               (stem + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TestFolder()
    {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TestFolder(const TestFolder&) = delete;
    TestFolder& operator=(const TestFolder&) = delete;
    //! Writes `text` to `name` (parent folders made) and returns its path.
    std::string write(const std::string& name, const std::string& text) const
    {
        std::filesystem::create_directories((path / name).parent_path());
        std::ofstream(path / name, std::ios::binary) << text;
        return (path / name).string();
    }
};

}  // namespace stratadem::testing
