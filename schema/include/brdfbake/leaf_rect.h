// Decoding and encoding of a leaf's rejection rectangle (fb::Leaf stores it on a 2^-15 grid
// over [−1, 1]²; 16-bit integers instead of four floats keep a leaf at 12 bytes).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "brdfbake/baked_library_generated.h"

namespace brdfbake::fb {

constexpr double kRectQuantum = 0x1p-15;  // grid step; [−1, 1] is 65536 steps
constexpr std::uint32_t kRectSteps = 65536;

inline double leaf_x0(const Leaf& l) { return l.x0() * kRectQuantum - 1.0; }
inline double leaf_y0(const Leaf& l) { return l.y0() * kRectQuantum - 1.0; }
inline double leaf_width(const Leaf& l) { return (l.width() + 1.0) * kRectQuantum; }
inline double leaf_height(const Leaf& l) { return (l.height() + 1.0) * kRectQuantum; }
inline double leaf_area(const Leaf& l) { return leaf_width(l) * leaf_height(l); }
// The point of the rectangle at fractions (u, v) of its sides.
inline void leaf_point(const Leaf& l, double u, double v, double* px, double* py) {
  *px = leaf_x0(l) + u * leaf_width(l);
  *py = leaf_y0(l) + v * leaf_height(l);
}
// Σ area · bound is what the alias table was built from; every reader uses this expression.
inline double leaf_volume(const Leaf& l) { return leaf_area(l) * double(l.bound()); }
// The rectangle stays inside [−1, 1]²: corner plus side at most 65536 steps.
inline bool leaf_rect_valid(const Leaf& l) {
  return std::uint32_t(l.x0()) + l.width() + 1 <= kRectSteps && std::uint32_t(l.y0()) + l.height() + 1 <= kRectSteps;
}

// Grid steps of [lo, hi] rounded outwards but kept within [cell_lo, cell_hi] (grid points
// themselves): writes the corner step and the side minus one step.
inline void encode_span(double lo, double hi, double cell_lo, double cell_hi, std::uint16_t* corner, std::uint16_t* side) {
  const double c0 = std::round((cell_lo + 1) / kRectQuantum), c1 = std::round((cell_hi + 1) / kRectQuantum);
  double k0 = std::max(c0, std::floor((lo + 1) / kRectQuantum));
  double k1 = std::min(c1, std::ceil((hi + 1) / kRectQuantum));
  if (k1 <= k0) {  // a degenerate span (the disk touches the cell in a point) still gets one step
    if (k0 + 1 <= c1) k1 = k0 + 1;
    else k0 = k1 - 1;
  }
  *corner = static_cast<std::uint16_t>(k0);
  *side = static_cast<std::uint16_t>(k1 - k0 - 1);
}

}  // namespace brdfbake::fb
