#pragma once
//! \file bonded_blocks.hpp  The bonded blocks of a layer: the connected components of its graph of intact
//! bonds, counting only bonds with both ends in the layer, that hold at least `min_size` elements. A layer
//! bonded in one piece is one block. Bonds form only between elements closer than the bond tolerance, so
//! a loosely packed layer can come out of bonding as several blocks, joined across "joints" by contacts
//! alone; such a joint parts without breaking a bond (docs/metrics.md, "The bonded blocks of a layer").
#include "core/io/snapshot_io.hpp"

#include <string>
#include <vector>

namespace stratadem {

//! Elements in fewer than this many per component are loose grains, not a block.
constexpr int bonded_block_min_elements = 5;

struct GroupBlocks {
    int elements = 0;  //!< elements of the group
    int blocks = 0;    //!< bonded blocks among them
};

//! `group[i]`: the group (layer, or horizon with its slivers) of frame slot i, in [0, ngroups), or -1 for
//! an element of none. Returns the elements and bonded blocks of each group. Bonds whose ids are not in
//! the frame, or broken, are skipped.
std::vector<GroupBlocks> bonded_blocks(const Frame& frame, const std::vector<int>& group, int ngroups,
                                       int min_size = bonded_block_min_elements);

//! The groups of a freshly bonded cover: the layer id of every free element (-1 for bodies); ngroups is
//! the largest layer id + 1.
std::vector<int> free_element_layers(const Frame& frame, int& ngroups);

//! One line for the run log: one block in each layer with elements, or which layers have how many.
std::string bonded_blocks_summary(const std::vector<GroupBlocks>& layers);

}  // namespace stratadem
