//! \file particle_file.cpp  Particle CSV reader.
#include "core/scene/particle_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <functional>
#include <unordered_map>
#include <stdexcept>

namespace stratadem {
namespace {

// Column order in the arrays below; x, y and r are required.
enum Column { col_x, col_y, col_r, col_material, col_layer, n_columns };
const std::array<std::string, n_columns> kColumnNames{"x", "y", "r", "material", "layer"};

std::string trim(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line)
{
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string field; std::getline(in, field, ',');) out.push_back(trim(field));
    if (!line.empty() && line.back() == ',') out.emplace_back();  // getline drops a trailing empty field
    return out;
}

//! Reports a bad field: "FILE:LINE: column 'NAME' = "VALUE": expected WHAT".
[[noreturn]] void bad(const std::string& where, int column, const std::string& value, const std::string& expected)
{
    throw ConfigError(where + ": column '" + kColumnNames[column] + "' = \"" + value + "\": expected " + expected);
}

double number(const std::string& where, int column, const std::string& field)
{
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        bad(where, column, field, column == col_r ? "a finite number > 0 (m)" : "a finite number (m)");
    return v;
}

//! A non-negative integer below `limit`, or -1 when the field is not one.
long index_below(const std::string& field, long limit)
{
    if (field.empty() || !std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return -1;
    errno = 0;
    const long v = std::strtol(field.c_str(), nullptr, 10);
    return errno == ERANGE || v >= limit ? -1 : v;
}

using FieldOf = std::array<int, n_columns>;  // field index of each column, -1 = absent

//! The column layout of a header line.
FieldOf read_header(const std::string& where, const std::string& line, bool material_required)
{
    const std::string expected = "columns x, y, r and optionally material, layer";
    FieldOf field_of;
    field_of.fill(-1);
    const auto fields = split(line);
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto c = std::find(kColumnNames.begin(), kColumnNames.end(), fields[i]) - kColumnNames.begin();
        if (c == n_columns) throw ConfigError(where + ": header column '" + fields[i] + "': expected " + expected);
        if (field_of[c] >= 0)
            throw ConfigError(where + ": header column '" + fields[i] + "' appears twice: expected " + expected);
        field_of[c] = int(i);
    }
    for (int c : {col_x, col_y, col_r})
        if (field_of[c] < 0)
            throw ConfigError(where + ": header \"" + trim(line) + "\" lacks column '" + kColumnNames[c] +
                              "': expected " + expected);
    if (material_required && field_of[col_material] < 0)
        throw ConfigError(where + ": header \"" + trim(line) +
                          "\" lacks column 'material': expected it, as particles.file.material is not given");
    return field_of;
}

//! Material index of a field holding a name from `names` or an index into it.
int material_of(const std::string& where, const std::string& field, const std::vector<std::string>& names)
{
    const auto it = std::find(names.begin(), names.end(), field);
    const long m = it != names.end() ? long(it - names.begin()) : index_below(field, long(names.size()));
    if (m < 0) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        bad(where, col_material, field,
            "a material name (" + list + ") or an index below " + std::to_string(names.size()));
    }
    return int(m);
}

//! Refuses two discs whose centres are closer than half the sum of their radii (coincident, or overlapping
//! so deeply that their springs would throw them apart at once), naming both lines. A grid of cells
//! 2 r_max wide finds the candidates.
void refuse_deep_overlaps(const ParticleTable& t, const std::vector<int>& line_of, const std::string& file)
{
    if (t.size() < 2) return;
    const double cell = 2.0 * *std::max_element(t.r.begin(), t.r.end());
    const auto index = [cell](double v) {
        return static_cast<long long>(std::clamp(std::floor(v / cell), -4.0e18, 4.0e18));
    };
    struct PairHash {
        std::size_t operator()(const std::pair<long long, long long>& k) const
        {
            return std::hash<long long>()(k.first) * 1000003u ^ std::hash<long long>()(k.second);
        }
    };
    std::unordered_map<std::pair<long long, long long>, std::vector<std::size_t>, PairHash> cells;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const long long cx = index(t.x[i]), cy = index(t.y[i]);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                const auto it = cells.find({cx + dx, cy + dy});
                if (it == cells.end()) continue;
                for (const std::size_t j : it->second) {
                    const double d = std::hypot(t.x[i] - t.x[j], t.y[i] - t.y[j]), sum = t.r[i] + t.r[j];
                    if (!(d < 0.5 * sum)) continue;
                    std::ostringstream msg;
                    msg.precision(9);
                    msg << file << ":" << line_of[j] << " and line " << line_of[i] << ": discs at (" << t.x[j] << ", "
                        << t.y[j] << ") r " << t.r[j] << " and (" << t.x[i] << ", " << t.y[i] << ") r " << t.r[i]
                        << " m are " << (d == 0 ? "coincident" : "overlapping by more than half their radii")
                        << " (centres " << d << " m apart): expected centres at least (r_i + r_j) / 2 = " << 0.5 * sum
                        << " m apart";
                    throw ConfigError(msg.str());
                }
            }
        cells[{cx, cy}].push_back(i);
    }
}

}  // namespace

ParticleTable parse_particle_csv(const std::string& text, const std::string& name_for_errors,
                                 const std::vector<std::string>& material_names, int default_material)
{
    if (default_material >= int(material_names.size()))
        throw std::invalid_argument("parse_particle_csv: default material index out of range");
    std::optional<FieldOf> field_of;  // set once the header is read
    std::size_t n_fields = 0;
    ParticleTable t;
    std::vector<int> line_of;  // the line of each row, for messages
    std::istringstream in(text);
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte order mark
        const std::string trimmed = trim(line);
        if (trimmed.empty() || trimmed[0] == '#') continue;
        const std::string where = name_for_errors + ":" + std::to_string(line_no);
        const auto fields = split(line);
        if (!field_of) {
            field_of = read_header(where, line, default_material < 0);
            n_fields = fields.size();
            continue;
        }
        if (fields.size() != n_fields)
            throw ConfigError(where + ": row \"" + trimmed + "\" has " + std::to_string(fields.size()) +
                              " fields: expected " + std::to_string(n_fields) + ", as in the header");
        const auto field = [&](int c) -> const std::string& { return fields[(*field_of)[c]]; };
        const auto has = [&](int c) { return (*field_of)[c] >= 0; };
        t.x.push_back(number(where, col_x, field(col_x)));  // m
        t.y.push_back(number(where, col_y, field(col_y)));  // m
        t.r.push_back(number(where, col_r, field(col_r)));  // m, > 0
        if (t.r.back() <= 0) bad(where, col_r, field(col_r), "a finite number > 0 (m)");
        t.material.push_back(has(col_material) ? material_of(where, field(col_material), material_names)
                                               : default_material);
        const long layer = has(col_layer) ? index_below(field(col_layer), long(INT_MAX)) : 0;
        if (layer < 0) bad(where, col_layer, field(col_layer), "an integer >= 0");
        t.layer.push_back(int(layer));
        line_of.push_back(line_no);
    }
    if (!field_of) throw ConfigError(name_for_errors + ": empty file: expected a header line with columns x,y,r");
    if (t.size() == 0)
        throw ConfigError(name_for_errors + ": no particle rows: expected at least one after the header");
    refuse_deep_overlaps(t, line_of, name_for_errors);
    return t;
}

ParticleTable read_particle_file(const std::string& path, const std::vector<std::string>& material_names,
                                 int default_material)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw ConfigError(path + ": is a directory: expected a particle CSV file");
    if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": particle file does not exist");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": particle file cannot be read (permission?)");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_particle_csv(text.str(), path, material_names, default_material);
}

}  // namespace stratadem
