#pragma once
//! \file scene_reader.hpp  Scene TOML -> validated SceneSpec (defaults filled), and back to TOML.
//! Every failure throws ConfigError naming the file, the dotted key, the value and what was expected.
#include "core/spec/config_error.hpp"
#include "core/spec/scene_spec.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stratadem {

//! Reads the scene file at `path`, applies `overrides` (each "dotted.key=value", the value parsed as
//! a TOML value or else taken as a string; array-of-table elements as `material[0].kn` or
//! `material.0.kn`), validates, and fills defaults. `seed`, when given, replaces `scene.seed`.
//! A relative `particles.file.path` is resolved against the folder of `path` (and made absolute).
SceneSpec read_scene(const std::string& path, const std::vector<std::string>& overrides = {},
                     std::optional<std::uint64_t> seed = {});

//! As read_scene, from TOML text; `name_for_errors` stands for the file in messages and its folder
//! resolves relative particle file paths.
SceneSpec parse_scene(const std::string& toml_text, const std::string& name_for_errors,
                      const std::vector<std::string>& overrides = {}, std::optional<std::uint64_t> seed = {});

//! The whole spec as TOML with every key written (source_file and resolved_toml are not). Numbers are
//! written so that they read back exactly: parse_scene(to_toml(s), ...) gives back s.
std::string to_toml(const SceneSpec& spec);

}  // namespace stratadem
