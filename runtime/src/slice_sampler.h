// Rejection sampling inside one slice: the hot path.
//
// Why samples are exactly ∝ g: a trial picks leaf i with probability V_i / ΣV (alias table,
// V_i = area_i · M_i), a point uniform in its rectangle (density 1/area_i) and a height uniform
// in [0, M_i); it accepts when height < g(p). The density of accepted points is therefore
//   Σ_i [p ∈ R_i] (V_i/ΣV)(1/area_i)(g(p)/M_i) = g(p)/ΣV,
// because the rectangles are disjoint and M_i ≥ g on R_i. A rejection restarts from the leaf
// choice, so the result is g(p)/∫g whatever error the stored leaf integrals have: only the
// bounds must be right. (The paper picks leaves by I_i and retries inside the leaf, which is
// exact only where I_i is.) The mean number of trials is ΣV / ∫g.
#pragma once

#include <algorithm>

#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "material_state.h"

namespace brdfbake::detail {

// The slot pick_leaf(s, u, ...) reads first, and the leaf it usually returns.
inline std::uint32_t pick_slot(const SliceState& s, double u) {
  return std::min(static_cast<std::uint32_t>(u * s.leaf_count), s.leaf_count - 1);
}

// Starts fetching what pick_leaf(s, u, ...) will read, ahead of the call.
inline void prefetch_pick(const SliceState& s, double u) {
#if defined(__GNUC__) || defined(__clang__)
  const std::uint32_t i = pick_slot(s, u);
  __builtin_prefetch(&s.alias[i]);
  __builtin_prefetch(&s.leaves[i]);
#else
  (void)s, (void)u;
#endif
}

// Alias-table pick (Walker/Vose) from one uniform: returns the leaf and a fresh uniform in
// [0, 1) recovered from the part of u the choice did not use.
inline const fb::Leaf& pick_leaf(const SliceState& s, double u, double* u_rest) {
  const double scaled = u * s.leaf_count;
  const std::uint32_t i = pick_slot(s, u);
  const double frac = std::min(scaled - i, 0x1.fffffffffffffp-1);
  // Leaf i is the pick of a whole column and of the own part of the others: fetching it
  // alongside slot i turns two dependent cache misses into one where they are out of cache
  // (docs/performance.md, "Sampling memory").
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(&s.leaves[i]);
#endif
  const AliasSlot& slot = s.alias[i];
  const double q = slot.keep * (1.0 / kSlotParts);  // exact
  if (frac < q) {
    *u_rest = std::min(frac / q, 0x1.fffffffffffffp-1);
    return s.leaves[i];
  }
  *u_rest = std::min((frac - q) / (1 - q), 0x1.fffffffffffffp-1);
  return s.leaves[slot.alias];
}

// The point of a trial in `leaf` at fractions (u, v). In a half slice the top half of v is a
// coin: heads mirror the point across the axis, and 2v or 2v − 1 (exact) places it. The kept
// side and its mirror then each get half of the trials with the density ∝ V_i the kept leaves
// give, which is the whole disk's, since g and so the right bounds are symmetric.
inline void trial_point(const SliceState& s, const fb::Leaf& leaf, double u, double v, double* px, double* py) {
  const double folds = s.fold_x + s.fold_y;  // 1 for a half
  const double heads = double(v >= 0.5) * folds;
  fb::leaf_point(leaf, u, v * (1 + folds) - heads, px, py);
  *px *= 1 - 2 * heads * s.fold_x;
  *py *= 1 - 2 * heads * s.fold_y;
}

// The proposal of one trial from the uniforms (u_leaf, u_y): a point uniform in a leaf picked
// ∝ V_i, as a direction in the slice's frame. Returns the leaf's bound M_i (the trial then
// accepts when u_height · M_i < g there), or 0 when the point fell outside the disk (g = 0).
inline double propose(const SliceState& s, double u_leaf, double u_y, Dir* d) {
  double u_x;
  const fb::Leaf& leaf = pick_leaf(s, u_leaf, &u_x);
  double px, py;
  trial_point(s, leaf, u_x, u_y, &px, &py);
  if (px * px + py * py >= 1.0) return 0.0;
  *d = disk_to_direction(s.map, px, py);
  return leaf.bound();
}

}  // namespace brdfbake::detail
