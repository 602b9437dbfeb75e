#pragma once
//! \file random.hpp  Seeded host random numbers, identical on every platform and compiler
//! (std:: distributions are implementation-defined, so we draw from the raw 64-bit stream).
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace stratadem {

class Random {
public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    //! Uniform in [0, 1).
    double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    //! Uniform integer in [0, n).
    std::uint64_t below(std::uint64_t n) { return engine_() % n; }

    //! The generator's whole state as text (std::mt19937_64's operator<<), for checkpoints.
    std::string state() const
    {
        std::ostringstream os;
        os << engine_;
        return os.str();
    }
    //! Restores a state() text; false (and the generator unchanged) if it is not one.
    bool set_state(const std::string& text)
    {
        std::istringstream is(text);
        std::mt19937_64 e;
        is >> e;
        if (is.fail()) return false;
        engine_ = e;
        return true;
    }

private:
    std::mt19937_64 engine_;
};

}  // namespace stratadem
