#pragma once
//! \file bond_band.hpp  The broken-bond band: the bond cross-check of the breach (docs/metrics.md,
//! "Breaching and the fault tip"). The broken bonds between free pregrowth elements, each placed at the
//! midpoint of its two elements, are linked when closer than 4 R̄ (as the strain band); the band is every
//! component with a midpoint within 4 R̄ of the basement fault between the tip and the hanging-wall
//! cut-off. It reaches the surface when it holds a bond of the top pregrowth horizon (two elements of its
//! layer or of a sliver merged into it) at most `surface_depth` below that horizon's surface. Unlike the
//! offset criterion it sees only what broke: a layer that parts along a joint it was never bonded across
//! has no broken bond there. A cover without bonds between its elements has no band.
#include "core/io/snapshot_io.hpp"
#include "repro/horizons.hpp"

#include <vector>

namespace stratadem {

//! Bonds inside one horizon's elements (free package-0 elements of its layer and its merged slivers).
struct LayerBonds {
    int bonds = 0;    //!< bonds with both ends among them
    int broken = 0;   //!< of those, broken
    int in_band = 0;  //!< of those, broken and in the broken-bond band
    int blocks = 0;   //!< bonded blocks among its elements (repro/bonded_blocks.hpp): 1 = one piece
};

struct BondBand {
    bool available = false;                   //!< some bond joins two free pregrowth elements
    int broken = 0;                           //!< broken bonds between free pregrowth elements
    int band_size = 0;                        //!< of those, in the band
    double x = metrics_nan, y = metrics_nan;  //!< the band's highest midpoint (NaN: no band)
    //! depth below the top pregrowth surface (its smoothed z at the nearest valid bin) of the band's
    //! shallowest bond of that horizon (NaN: none)
    double top_depth = metrics_nan;
    bool at_top = false;  //!< top_depth <= surface_depth (any depth when surface_depth <= 0): it reaches the surface
};

struct BondBandResult {
    std::vector<LayerBonds> layers;  //!< one per horizon, in order; zeros for growth horizons
    BondBand band;
};

//! `top`: index into `horizons` of the top pregrowth horizon (-1: none); `surface_depth` in m.
BondBandResult broken_bond_band(const Frame& frame, const std::vector<Horizon>& horizons, int top,
                                const FaultTrace& fault, double surface_depth);

}  // namespace stratadem
