#pragma once
//! \file json_number.hpp  A number as every stratadem JSON file writes it: NaN (and infinity) as null.
#include <nlohmann/json.hpp>

#include <cmath>

namespace stratadem {

inline nlohmann::json json_number(double v)
{
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace stratadem
