#pragma once
//! \file thermo_log.hpp  thermo.csv of a run directory: a time series of the run (as LAMMPS's thermo
//! output), one row every `output.thermo_every` steps, taken at the first chunk boundary at or past
//! each multiple of it, so a resumed run writes the same rows as one that was never stopped.
//!
//! Columns (units in the header): step, time_s (model time), slip_m (fault-fold runs: hanging-wall
//! slip), stage, elements (free particles), bonds_intact, bonds_broken, kinetic_J, elastic_J
//! (pair and wall springs), kinetic_to_elastic (their ratio: small when the loading is quasi-static;
//! nan while nothing is strained),
//! max_speed_m_s, dt_s. Energies are J per metre of thickness, from fixed-order sums.
#include <cstdio>
#include <string>

namespace stratadem {

class Engine;

class ThermoLog {
public:
    //! Starts `run_dir`/thermo.csv with its header (every = 0: no file, no rows). With
    //! `resume_step` >= 0 (a resumed run), keeps the existing rows up to that step and appends after them.
    ThermoLog(const std::string& run_dir, long every, bool with_slip, long resume_step = -1);
    ~ThermoLog();
    ThermoLog(const ThermoLog&) = delete;
    ThermoLog& operator=(const ThermoLog&) = delete;

    //! Writes a row when one is due at the engine's step count (flushed at once).
    void maybe_write(const Engine& e, const char* stage, double slip_m = 0);

    //! The header line (without the newline) for these columns.
    static std::string header(bool with_slip);

private:
    std::FILE* file_ = nullptr;
    long every_ = 0;
    long next_ = 0;  //!< step count of the next row due
    bool with_slip_ = false;
    std::string path_;
};

}  // namespace stratadem
