//! \file bond_band.cpp  Broken bonds between pregrowth elements, and the band they form from the fault.
#include "repro/bond_band.hpp"

#include "repro/bonded_blocks.hpp"
#include "repro/fault_band.hpp"

#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace stratadem {

namespace {

//! Smoothed z of horizon h at the valid bin nearest to x (NaN: none within 3 bins).
double surface_at(const Horizon& h, double x)
{
    if (h.x.empty() || !(h.bin_width > 0)) return metrics_nan;
    const long c = std::lround((x - h.x.front()) / h.bin_width);
    for (long d = 0; d <= 3; ++d)
        for (const long i : {c - d, c + d})
            if (i >= 0 && i < static_cast<long>(h.size()) && h.valid(static_cast<std::size_t>(i)))
                return h.z[static_cast<std::size_t>(i)];
    return metrics_nan;
}

}  // namespace

BondBandResult broken_bond_band(const Frame& frame, const std::vector<Horizon>& horizons, int top,
                                const FaultTrace& fault, double surface_depth)
{
    BondBandResult out;
    out.layers.resize(horizons.size());
    std::unordered_map<int, int> horizon_of_layer;  // a sliver belongs to the horizon it merged into
    for (std::size_t k = 0; k < horizons.size(); ++k) {
        const Horizon& h = horizons[k];
        if (h.package != 0 || h.layer < 0) continue;
        horizon_of_layer[h.layer] = static_cast<int>(k);
        for (const int l : h.merged) horizon_of_layer[l] = static_cast<int>(k);
    }
    std::unordered_map<std::int64_t, int> slot_of_id;  // free pregrowth elements only
    for (std::size_t i = 0; i < frame.id.size(); ++i)
        if (frame.body[i] < 0 && frame.package[i] == 0) slot_of_id[frame.id[i]] = static_cast<int>(i);
    auto horizon_of = [&](int slot) {
        const auto it = horizon_of_layer.find(frame.layer[slot]);
        return it == horizon_of_layer.end() ? -1 : it->second;
    };

    std::vector<int> group(frame.id.size(), -1);
    for (const auto& [id, slot] : slot_of_id) group[slot] = horizon_of(slot);
    const std::vector<GroupBlocks> blocks = bonded_blocks(frame, group, static_cast<int>(horizons.size()));
    for (std::size_t k = 0; k < horizons.size(); ++k) out.layers[k].blocks = blocks[k].blocks;

    // the broken bonds at their midpoints; bonds inside one horizon counted per horizon
    std::vector<double> mx, my;
    std::vector<int> owner;  // horizon whose elements both ends are (-1: between horizons)
    for (std::size_t b = 0; b < frame.bond_a.size(); ++b) {
        const auto ia = slot_of_id.find(frame.bond_a[b]), ib = slot_of_id.find(frame.bond_b[b]);
        if (ia == slot_of_id.end() || ib == slot_of_id.end()) continue;
        out.band.available = true;
        const int ha = horizon_of(ia->second), hb = horizon_of(ib->second);
        const int h = ha == hb ? ha : -1;
        if (h >= 0) ++out.layers[h].bonds;
        if (!frame.bond_broken[b]) continue;
        if (h >= 0) ++out.layers[h].broken;
        mx.push_back(0.5 * (frame.x[ia->second] + frame.x[ib->second]));
        my.push_back(0.5 * (frame.y[ia->second] + frame.y[ib->second]));
        owner.push_back(h);
    }
    out.band.broken = static_cast<int>(mx.size());
    if (mx.empty()) return out;

    const double reach = 4.0 * mean_free_radius(frame);  // 4 R̄: link and seed distance, as the strain band
    std::vector<int> members(mx.size());
    std::iota(members.begin(), members.end(), 0);
    const std::vector<char> in_band = fault_band(mx, my, members, reach, reach, fault);
    for (std::size_t k = 0; k < mx.size(); ++k) {
        if (!in_band[k]) continue;
        ++out.band.band_size;
        if (owner[k] >= 0) ++out.layers[owner[k]].in_band;
        if (owner[k] >= 0 && owner[k] == top) {
            const double depth = surface_at(horizons[top], mx[k]) - my[k];
            if (!(depth >= out.band.top_depth)) out.band.top_depth = depth;  // NaN start: the first one wins
            if (surface_depth <= 0 || depth <= surface_depth) out.band.at_top = true;
        }
        if (!(my[k] <= out.band.y)) out.band.y = my[k], out.band.x = mx[k];  // NaN start: the first one wins
    }
    return out;
}

}  // namespace stratadem
