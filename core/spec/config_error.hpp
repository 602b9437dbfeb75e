#pragma once
//! \file config_error.hpp  The one exception type for bad input files (scene TOML, particle CSV).
#include <stdexcept>
#include <string>

namespace stratadem {

//! A configuration error whose message is ready to show a user. It always names the file, the key
//! (dotted path such as `material[1].kn`, or a CSV line and column), the offending value and what
//! was expected, e.g.
//!   `scene.toml:12: key 'time.dt' = -0.001: expected a number > 0 (s) or "auto"`.
struct ConfigError : std::runtime_error {
    explicit ConfigError(const std::string& message) : std::runtime_error(message) {}

    //! Formats "WHERE: key 'KEY' = VALUE: expected EXPECTED"; WHERE is a file name, optionally with ":line".
    ConfigError(const std::string& where, const std::string& key, const std::string& value, const std::string& expected)
        : std::runtime_error(where + ": key '" + key + "' = " + value + ": expected " + expected)
    {
    }
};

}  // namespace stratadem
