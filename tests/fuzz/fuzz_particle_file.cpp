// libFuzzer target: parse_particle_csv on arbitrary text. It may only ever throw ConfigError, and a
// table it accepts must hold finite coordinates, radii > 0, known materials and layers >= 0.
#include "core/scene/particle_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::vector<std::string> names{"sand", "shale", "0"};
    // the last byte chooses whether a default material is given (then the material column is optional)
    const int default_material = size > 0 && (data[size - 1] & 1) ? 1 : -1;
    const std::string text(reinterpret_cast<const char*>(data), size);
    stratadem::ParticleTable t;
    try {
        t = stratadem::parse_particle_csv(text, "fuzz.csv", names, default_material);
    } catch (const stratadem::ConfigError&) {
        return 0;  // refused with a message: fine
    }
    const std::size_t n = t.size();
    bool ok = n > 0 && t.y.size() == n && t.r.size() == n && t.material.size() == n && t.layer.size() == n;
    for (std::size_t i = 0; ok && i < n; ++i)
        ok = std::isfinite(t.x[i]) && std::isfinite(t.y[i]) && std::isfinite(t.r[i]) && t.r[i] > 0 &&
             t.material[i] >= 0 && t.material[i] < int(names.size()) && t.layer[i] >= 0;
    if (!ok) {
        std::fprintf(stderr, "accepted a table that breaks its contract (%zu rows)\n", n);
        std::abort();
    }
    return 0;
}
