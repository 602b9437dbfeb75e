#pragma once
//! \file json_number.hpp  A number as every stratadem JSON file writes it: NaN (and infinity) as null; and read
//! back: a missing or null key as NaN.
#include <nlohmann/json.hpp>

#include <cmath>

namespace stratadem {

inline nlohmann::json json_number(double v)
{
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

//! The number `name` of the object `j`; NaN when it is missing or not a number (null).
inline double json_number_or_nan(const nlohmann::json& j, const char* name)
{
    const auto it = j.find(name);
    return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

}  // namespace stratadem
