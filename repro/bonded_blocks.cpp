//! \file bonded_blocks.cpp  Components of each layer's intact-bond graph (see bonded_blocks.hpp).
#include "repro/bonded_blocks.hpp"

#include "repro/disjoint_sets.hpp"

#include <algorithm>
#include <unordered_map>

namespace stratadem {

std::vector<GroupBlocks> bonded_blocks(const Frame& frame, const std::vector<int>& group, int ngroups, int min_size)
{
    const int n = static_cast<int>(frame.id.size());
    std::unordered_map<std::int64_t, int> slot_of_id;
    for (int i = 0; i < n; ++i)
        if (group[i] >= 0) slot_of_id[frame.id[i]] = i;
    DisjointSets sets(n);
    for (std::size_t b = 0; b < frame.bond_a.size(); ++b) {
        if (frame.bond_broken[b]) continue;
        const auto ia = slot_of_id.find(frame.bond_a[b]), ib = slot_of_id.find(frame.bond_b[b]);
        if (ia == slot_of_id.end() || ib == slot_of_id.end()) continue;
        if (group[ia->second] == group[ib->second]) sets.unite(ia->second, ib->second);
    }
    std::vector<int> size(n, 0);
    for (int i = 0; i < n; ++i)
        if (group[i] >= 0) ++size[sets.find(i)];
    std::vector<GroupBlocks> out(std::max(ngroups, 0));
    for (int i = 0; i < n; ++i) {
        if (group[i] < 0 || group[i] >= ngroups) continue;
        ++out[group[i]].elements;
        if (sets.find(i) == i && size[i] >= min_size) ++out[group[i]].blocks;  // once, at its representative
    }
    return out;
}

std::vector<int> free_element_layers(const Frame& frame, int& ngroups)
{
    std::vector<int> group(frame.id.size(), -1);
    ngroups = 0;
    for (std::size_t i = 0; i < frame.id.size(); ++i)
        if (frame.body[i] < 0 && frame.layer[i] >= 0) {
            group[i] = frame.layer[i];
            ngroups = std::max(ngroups, frame.layer[i] + 1);
        }
    return group;
}

std::string bonded_blocks_summary(const std::vector<GroupBlocks>& layers_blocks)
{
    std::string odd;
    int layers = 0, single = 0;
    for (std::size_t l = 0; l < layers_blocks.size(); ++l) {
        if (layers_blocks[l].elements == 0) continue;  // no layer of that id
        const int k = layers_blocks[l].blocks;
        ++layers;
        if (k == 1) {
            ++single;
            continue;
        }
        odd += (odd.empty() ? "" : ", ") + std::string("layer ") + std::to_string(l) + ": " + std::to_string(k);
    }
    const std::string what = "bonded blocks of " + std::to_string(bonded_block_min_elements) + "+ elements";
    if (single == layers) return what + ": one in each of the " + std::to_string(layers) + " layers";
    return what + ": one in " + std::to_string(single) + " of " + std::to_string(layers) + " layers; " + odd +
           " (joined by contacts only, across gaps above the bond tolerance)";
}

}  // namespace stratadem
