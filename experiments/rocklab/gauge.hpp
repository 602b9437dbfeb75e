#pragma once
//! \file gauge.hpp  The sample's own axial strain, as an extensometer on the specimen measures it:
//! the distance between the mean heights of the particles that start in its bottom and its top
//! `fraction` of the height (chosen by permanent id, so reordering does not matter). Unlike the
//! platen separation it carries no compliance of the platen contacts.
#include "kernels/state.hpp"

namespace stratadem {

class GaugeParticles {
public:
    GaugeParticles(const State& s, double fraction);
    //! Mean height of the top set minus that of the bottom set, m (fixed-order sums).
    double length(const State& s) const;

private:
    View1<int> group_;  //!< per id: -1 bottom set, +1 top set, 0 neither
    int n_bottom_ = 0, n_top_ = 0;
};

}  // namespace stratadem
