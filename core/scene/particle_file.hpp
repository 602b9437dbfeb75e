#pragma once
//! \file particle_file.hpp  Particle CSV files: header x,y,r[,material][,layer] in any order (SI units).
//! Blank lines and lines starting with '#' are ignored. Every failure throws ConfigError naming the
//! file, the line, the column and the value.
#include "core/spec/config_error.hpp"

#include <string>
#include <vector>

namespace stratadem {

//! One row per particle.
struct ParticleTable {
    std::vector<double> x, y;   //!< centre, m
    std::vector<double> r;      //!< radius, m (> 0)
    std::vector<int> material;  //!< index into the scene's materials
    std::vector<int> layer;     //!< layer id >= 0 (0 when the file has no layer column)
    std::size_t size() const { return x.size(); }
};

//! Reads the CSV file at `path`. The `material` column holds a name from `material_names` or a
//! 0-based index into it; without that column every row gets `default_material`, and a negative
//! `default_material` means the column is required.
ParticleTable read_particle_file(const std::string& path, const std::vector<std::string>& material_names,
                                 int default_material = -1);

//! As read_particle_file, from CSV text; `name_for_errors` stands for the file in messages.
ParticleTable parse_particle_csv(const std::string& text, const std::string& name_for_errors,
                                 const std::vector<std::string>& material_names, int default_material = -1);

}  // namespace stratadem
