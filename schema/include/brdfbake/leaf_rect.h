// Decoding and encoding of a leaf's rejection rectangle (fb::Leaf stores it on a 2^-15 grid
// over [−1, 1]²; 16-bit integers instead of four floats keep a leaf at 12 bytes).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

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

// The rectangle a leaf of square (depth, ix, iy) stores (the square is the (ix, iy)-th of side
// 65536 >> depth steps): the bounding box of the square's part of the disk, rounded outwards
// to the grid and kept within the square, or a one-step sliver at the square's corner when the
// square misses the disk. Exact in integers: in steps about the centre the disk is
// x² + y² < 2^30 and the widest chord of a band of rows, at the row nearest the centre
// (distance d), reaches ±√(2^30 − d²), so the box ends at the ceiling of that root. The
// compiler stores it and the section filter predicts it, so they agree on every machine.
// A sliver also stands for a square that touches the disk in a chord too short to round to a
// step: its side is one step, inside the square.
inline void disk_rect(int depth, std::uint32_t ix, std::uint32_t iy, std::uint16_t* x0, std::uint16_t* y0,
                      std::uint16_t* width, std::uint16_t* height) {
  constexpr std::int64_t kCentre = kRectSteps / 2, kRadius2 = kCentre * kCentre;
  const std::int64_t size = std::int64_t(kRectSteps) >> depth, sx = ix * size, sy = iy * size;
  auto nearest = [&](std::int64_t lo) {  // distance from the centre to the band [lo, lo + size]
    return lo <= kCentre && lo + size >= kCentre ? 0 : std::min(std::llabs(lo - kCentre), std::llabs(lo + size - kCentre));
  };
  auto ceil_sqrt = [](std::int64_t n) {
    auto r = static_cast<std::int64_t>(std::sqrt(double(n)));
    while (r * r > n) --r;
    while ((r + 1) * (r + 1) <= n) ++r;
    return r * r == n ? r : r + 1;
  };
  const std::int64_t far_x = std::max(std::llabs(sx - kCentre), std::llabs(sx + size - kCentre));
  const std::int64_t far_y = std::max(std::llabs(sy - kCentre), std::llabs(sy + size - kCentre));
  if (far_x * far_x + far_y * far_y <= kRadius2) {  // the square lies in the disk: all of it (no root)
    *x0 = static_cast<std::uint16_t>(sx), *y0 = static_cast<std::uint16_t>(sy);
    *width = *height = static_cast<std::uint16_t>(size - 1);
    return;
  }
  const std::int64_t near_x = nearest(sx), near_y = nearest(sy);
  const bool in_disk = near_x * near_x + near_y * near_y < kRadius2;
  auto span = [&](std::int64_t lo, std::int64_t other_near, std::uint16_t* corner, std::uint16_t* side) {
    std::int64_t k0 = lo, k1 = lo;
    if (in_disk) {
      const std::int64_t reach = ceil_sqrt(kRadius2 - other_near * other_near);
      k0 = std::max(lo, kCentre - reach), k1 = std::min(lo + size, kCentre + reach);
    }
    if (k1 <= k0) {  // a sliver: one step
      if (k0 + 1 <= lo + size) k1 = k0 + 1;
      else k0 = k1 - 1;
    }
    *corner = static_cast<std::uint16_t>(k0);
    *side = static_cast<std::uint16_t>(k1 - k0 - 1);
  };
  span(sx, near_y, x0, width);
  span(sy, near_x, y0, height);
}

}  // namespace brdfbake::fb
