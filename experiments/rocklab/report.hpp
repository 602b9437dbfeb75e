#pragma once
//! \file report.hpp  Lab results as JSON and curves as CSV (SI units, stated in the column names).
#include "experiments/rocklab/tests.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace stratadem {

//! The curve of a test: one row per record, header with units.
std::string curve_csv(const LoadTest& t);

//! Everything a test measured, without its curve.
nlohmann::json load_test_json(const LoadTest& t, double ke_ratio_bound);

nlohmann::json mohr_coulomb_json(const MohrCoulombFit& f);

//! The material block as the scene files write it (name, density, kn, ks, mu, c0, eps_b, bond).
nlohmann::json material_json(const MaterialSpec& m);

}  // namespace stratadem
