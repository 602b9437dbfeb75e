#pragma once
//! \file resolution.hpp  The one owner of the model resolution: its names, and how lengths and the cohesion
//! force scale with it. Fault-fold scenes ([fault_fold]) and the rock laboratory ([lab]) both use it, so the
//! calibration at a resolution is made with the same elements as the experiments it calibrates.
//!
//! Lengths given "at paper resolution" (element radii, layer thickness, bond tolerance) are multiplied
//! by length_scale(): 1 (paper), 2 (medium), 4 (coarse). The cohesion C0 of a contact is a force per
//! contact, so C0 ~ c * 2 r keeps the bulk cohesion c of the material at every resolution: it scales as
//! the radii do (cohesion_scale()).
#include <stdexcept>
#include <string>
#include <vector>

namespace stratadem {

//! Finest first: the order is the order of refinement (paper < medium < coarse).
enum class Resolution { paper = 0, medium = 1, coarse = 2 };

//! "paper", "medium", "coarse", in the order of the enum.
inline const std::vector<std::string>& resolution_names()
{
    static const std::vector<std::string> names{"paper", "medium", "coarse"};
    return names;
}

inline const std::string& to_string(Resolution r)
{
    return resolution_names()[static_cast<std::size_t>(r)];
}

//! The resolution named `name`; throws std::invalid_argument naming what is expected.
inline Resolution parse_resolution(const std::string& name)
{
    const auto& n = resolution_names();
    for (std::size_t k = 0; k < n.size(); ++k)
        if (n[k] == name) return static_cast<Resolution>(k);
    throw std::invalid_argument("resolution '" + name + "' must be coarse, medium or paper");
}

//! Factor on every length given at paper resolution.
inline double length_scale(Resolution r)
{
    return r == Resolution::paper ? 1.0 : r == Resolution::medium ? 2.0 : 4.0;
}

//! Factor on the cohesion force C0 of a contact (a force per contact: it scales with the radii).
inline double cohesion_scale(Resolution r)
{
    return length_scale(r);
}

}  // namespace stratadem
