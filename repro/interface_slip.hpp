#pragma once
//! \file interface_slip.hpp  Slip on the layer interfaces of a pregrowth cover, from the particle tracks
//! (docs/metrics.md, "Interface slip"): between two frames, for each pair of touching elements across the
//! interface of two consecutive pregrowth layers, the jump of the displacement across it, each side's
//! displacement fitted by an affine field over its own layer, along the interface's tangent. Continuous
//! deformation (rigid motion, shear, bending at the scale of the fit) leaves no jump: only slip between the
//! layers does. Canonical frame (hanging wall on the right, +x). Lengths in m.
#include "core/io/snapshot_io.hpp"

#include <vector>

namespace stratadem {

struct InterfaceSlipOptions {
    double bin_width = 100.0;        //!< m: x bins of the profiles, from x = 0
    double contact_tolerance = 0.1;  //!< a pair across an interface: centres closer than (1 + tol)(r_a + r_b)
    double fit_radius = 0.0;         //!< m: each side's affine fit over its layer's elements this near; <= 0: 4 R̄
    int min_points = 4;              //!< fewer elements of a side within the fit radius: the pair is skipped
    double far_field = 1000.0;       //!< m from the left end (the footwall): an interface's regional height
};

//! One interface's slip between two frames, binned in x (bins of options.bin_width from x = 0).
struct InterfaceIncrement {
    int lower_layer = -1, upper_layer = -1;  //!< the layer ids on either side
    double z_ref = 0.0;  //!< m: median height of its pairs within far_field of the left end (all of them if none)
    int pairs = 0;       //!< pairs measured
    //! m: mean tangential slip of the pairs whose midpoint (in `from`) lies in each bin; NaN where none.
    //! Positive: the upper layer moved towards +x relative to the lower one.
    std::vector<double> slip;
    std::vector<int> count;  //!< pairs per bin
};

struct InterfaceSlipIncrement {
    double fit_radius = 0.0;  //!< m, as used
    int bins = 0;
    std::vector<InterfaceIncrement> interfaces;  //!< ascending lower layer
};

//! The slip on every interface of consecutive pregrowth layers (package 0, free elements present in both
//! frames, matched by id) between `from` and `to`, over a section `width` m wide. The interface's tangent at a
//! pair is that of the total-least-squares line through the midpoints of the interface's pairs within twice
//! the fit radius (at least 3, else the pair is skipped). Throws std::invalid_argument for frames whose
//! per-particle vectors differ in length or options out of range.
InterfaceSlipIncrement interface_slip_increment(const Frame& from, const Frame& to, double width,
                                                const InterfaceSlipOptions& options);

//! The slip on an interface accumulated over increments: per bin the sum of the increments' bin means
//! (a bin an increment did not measure adds nothing), and how many increments measured it.
struct InterfaceSlipProfile {
    int lower_layer = -1, upper_layer = -1;
    double z_ref = 0.0;  //!< m: from the first increment that had the interface
    std::vector<double> slip;
    std::vector<int> increments;
};

//! The cumulative slip on each interface, keyed by its lower layer.
class InterfaceSlipAccumulator {
public:
    void add(const InterfaceSlipIncrement& increment);
    const std::vector<InterfaceSlipProfile>& profiles() const { return profiles_; }

private:
    std::vector<InterfaceSlipProfile> profiles_;  //!< ascending lower layer
};

//! Which slip makes a zone: either sense, or one. Up-dip is negative slip (the upper layer towards -x, the
//! footwall: up the monocline's limb, the flexural-slip sense); down-dip is positive.
enum class SlipSense { either, up_dip, down_dip };

//! The zone of an interface's cumulative slip at `threshold` m within the window of bins whose centres lie in
//! [x_lo, x_hi]: from the first to the last window bin whose slip in `sense` (|slip|, -slip or slip) reaches
//! the threshold (the envelope: the slip changes sign from bin to bin across a zone, so the bins above the
//! threshold need not touch); its outer bin edges. Empty (first < 0) when no window bin reaches it.
struct InterfaceSlipZone {
    int first = -1, last = -1;
    double x0 = 0.0, x1 = 0.0;          //!< m
    double max_abs = 0.0, x_max = 0.0;  //!< m: the window's largest |slip| and its bin centre
    //! m: the window's most negative and most positive slip, 0 when none is (whatever the threshold)
    double most_negative = 0.0, most_positive = 0.0;
    bool at_window_edge = false;  //!< the zone holds the window's first or last bin
    double width() const { return first < 0 ? 0.0 : x1 - x0; }
};
InterfaceSlipZone interface_slip_zone(const std::vector<double>& slip, double bin_width, double threshold, double x_lo,
                                      double x_hi, SlipSense sense = SlipSense::either);

//! What the bins within `far_field` of either end of the section say (no slip from the fold is expected
//! there): the mean slip of each far field (a uniform slide of the layers above the interface shows there)
//! and the noise of the measurement, the standard deviation about each far field's own mean, pooled.
struct InterfaceSlipFarField {
    double footwall_mean = 0.0, hanging_wall_mean = 0.0;  //!< m: left (x <= far_field), right far field
    double noise = 0.0;                                   //!< m; 0 when fewer than 2 bins in each
};
InterfaceSlipFarField interface_slip_far_field(const std::vector<double>& slip, double bin_width, double far_field);

}  // namespace stratadem
