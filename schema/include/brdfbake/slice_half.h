// A slice stored on one side of its symmetry axis (fb::SliceHalf, schema/baked_library.fbs):
// which root children the tree drops, where its leaves may lie, and the mirror across the axis.
// The compiler, the runtime's checks and the tests that probe bounds share these.
#pragma once

#include <cstdint>

#include "brdfbake/baked_library_generated.h"

namespace brdfbake::fb {

constexpr std::uint32_t kLeafLinkBit = 0x80000000u;  // Node.link: a leaf index follows
constexpr std::uint32_t kMirrorLink = 0xffffffffu;   // Node.link: the mirror image of a sibling
constexpr std::uint32_t kGridMidline = 32768;        // the axis x = 0 or y = 0 on the leaf grid

// Whether root child c (x-major: (−,−), (+,−), (−,+), (+,+)) lies on the side a half drops.
inline bool drops_root_child(SliceHalf half, int c) {
  return half == SliceHalf::lower ? (c >> 1) != 0 : half == SliceHalf::left ? (c & 1) != 0 : false;
}

// Whether a leaf's rectangle stays on the kept side (it may end on the axis).
inline bool leaf_on_kept_side(SliceHalf half, const Leaf& l) {
  if (half == SliceHalf::lower) return std::uint32_t(l.y0()) + l.height() + 1 <= kGridMidline;
  if (half == SliceHalf::left) return std::uint32_t(l.x0()) + l.width() + 1 <= kGridMidline;
  return true;
}

// The mirror image of disk point (x, y) across the half's axis (no change for a whole slice).
inline void mirror_across_axis(SliceHalf half, double* x, double* y) {
  if (half == SliceHalf::lower) *y = -*y;
  if (half == SliceHalf::left) *x = -*x;
}

// Calls f(x, y) for disk point (x, y) and, in a half, for its mirror image: the points a kept
// leaf's bound must hold at (the bound tests and the campaign probe both).
template <class F>
void at_point_and_mirror(SliceHalf half, double x, double y, F&& f) {
  f(x, y);
  if (half == SliceHalf::whole) return;
  mirror_across_axis(half, &x, &y);
  f(x, y);
}

// The point on the kept side that stands for (x, y): itself there, else its mirror image, whose
// leaf's mirror holds (x, y).
inline void fold_onto_kept_side(SliceHalf half, double* x, double* y) {
  if (half == SliceHalf::lower && *y > 0) *y = -*y;
  if (half == SliceHalf::left && *x > 0) *x = -*x;
}

}  // namespace brdfbake::fb
