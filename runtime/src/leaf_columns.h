// A slice's alias table laid out for the hot path: one 32-byte column per leaf holding the
// column's probability and both leaves it can return, so that a pick reads one half cache
// line instead of a slot and then a leaf elsewhere. Sampling an anisotropic material reads
// these at random over megabytes (a brushed Ward–Dür's 450 slices: 6.3 MB), where every trial
// used to wait for the slot and, after it, for the alias side's leaf.
#pragma once

#include <cstdint>

#include "alias_table.h"
#include "brdfbake/baked_library_generated.h"

namespace brdfbake::detail {

struct alignas(32) LeafColumn {
  float probability;      // keep `own` when the scaled remainder is below this, else `other`
  float inv_probability;  // 1/probability (0 where own is never kept): the own side's rescale
  fb::Leaf own, other;
};
static_assert(sizeof(LeafColumn) == 32, "a column is half a cache line");

// Columns [0, n) from a slice's alias table over its leaves.
inline void build_leaf_columns(const AliasSlot* table, const fb::Leaf* leaves, std::uint32_t n, LeafColumn* out) {
  for (std::uint32_t i = 0; i < n; ++i) {
    const float q = table[i].probability;
    out[i] = {q, q > 0 ? static_cast<float>(1 / double(q)) : 0.0f, leaves[i], leaves[table[i].alias]};
  }
}

}  // namespace brdfbake::detail
