// libFuzzer target: parse_scene on arbitrary text. It may only ever throw ConfigError, and a scene it
// accepts must read back from its resolved TOML to the same resolved TOML (docs/robustness.md).
#include "core/scene/scene_reader.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    // a folder that does not exist: relative particle and include paths resolve to nothing
    const std::string name = "/nonexistent-stratadem-fuzz/scene.toml";
    stratadem::SceneSpec spec;
    try {
        spec = stratadem::parse_scene(text, name);
    } catch (const stratadem::ConfigError&) {
        return 0;  // refused with a message: fine
    }
    std::string again;
    try {
        again = stratadem::to_toml(stratadem::parse_scene(spec.resolved_toml, name));
    } catch (const stratadem::ConfigError& e) {
        std::fprintf(stderr, "resolved TOML refused on reading back: %s\n%s\n", e.what(), spec.resolved_toml.c_str());
        std::abort();
    }
    if (again != stratadem::to_toml(spec)) {
        std::fprintf(stderr, "resolved TOML reads back differently:\n%s\n---\n%s\n", spec.resolved_toml.c_str(),
                     again.c_str());
        std::abort();
    }
    return 0;
}
