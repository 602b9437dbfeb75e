//! \file thermo_log.cpp  thermo.csv (see thermo_log.hpp).
#include "experiments/runtime/thermo_log.hpp"

#include "core/io/atomic_file.hpp"
#include "core/io/text_file.hpp"
#include "kernels/bonds.hpp"
#include "kernels/diagnostics.hpp"
#include "kernels/energy_budget.hpp"
#include "kernels/engine.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace stratadem {

std::string ThermoLog::header(bool with_slip)
{
    return std::string("step,time_s,") + (with_slip ? "slip_m," : "") +
           "stage,elements,bonds_intact,bonds_broken,kinetic_J,elastic_J,kinetic_to_elastic,max_speed_m_s,dt_s";
}

namespace {

//! The rows of an existing thermo.csv up to `step` (a torn last line, from a kill, is dropped).
std::string rows_up_to(const std::string& path, long step, const std::string& header)
{
    std::string kept = header + "\n";
    if (!std::filesystem::exists(path)) return kept;
    std::istringstream in(read_text_file(path));
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        if (in.eof()) break;  // no newline after it: torn by a kill
        char* end = nullptr;
        const long s = std::strtol(line.c_str(), &end, 10);
        if (end == line.c_str() || *end != ',' || s > step) break;
        kept += line + "\n";
    }
    return kept;
}

}  // namespace

ThermoLog::ThermoLog(const std::string& run_dir, long every, bool with_slip, long resume_step)
    : every_(every), with_slip_(with_slip), path_((std::filesystem::path(run_dir) / "thermo.csv").string())
{
    if (every_ <= 0) return;
    const long from = resume_step < 0 ? 0 : resume_step;
    next_ = resume_step < 0 ? 0 : (from / every_ + 1) * every_;
    write_file_atomically(path_,
                          resume_step < 0 ? header(with_slip_) + "\n" : rows_up_to(path_, from, header(with_slip_)));
    file_ = std::fopen(path_.c_str(), "a");
    if (!file_) throw std::runtime_error("cannot append to '" + path_ + "': " + std::strerror(errno));
}

ThermoLog::~ThermoLog()
{
    if (file_) std::fclose(file_);
}

void ThermoLog::maybe_write(const Engine& e, const char* stage, double slip_m)
{
    if (!file_ || e.step_count() < next_) return;
    while (next_ <= e.step_count()) next_ += every_;
    const EnergyBudget b = energy_budget(e);
    const double elastic = b.elastic();
    const int broken = count_broken(e.bonds());
    char buf[512];
    int n = std::snprintf(buf, sizeof buf, "%ld,%.9g,", e.step_count(), e.time());
    if (with_slip_) n += std::snprintf(buf + n, sizeof buf - n, "%.9g,", slip_m);
    std::snprintf(buf + n, sizeof buf - n, "%s,%d,%d,%d,%.9g,%.9g,%.6g,%.6g,%.9g\n", stage, count_free(e.state()),
                  e.bonds().count - broken, broken, b.kinetic, elastic, elastic > 0 ? b.kinetic / elastic : NAN,
                  fastest_particle(e.state()).speed, e.params().dt);
    std::fputs(buf, file_);
    std::fflush(file_);
}

}  // namespace stratadem
