// The map between the hemisphere and the unit disk the quadtrees live on.
//
// brdfbake uses the equal-area (Lambert azimuthal) map, not the paper's orthographic projection:
//   p = (x, y) / sqrt(1 + z),  |p|² = 1 − z;   inverse: z = 1 − |p|², (x, y) = p · sqrt(2 − |p|²).
// Its Jacobian is constant, dω = 2 dA(p), so a density ∝ f·cos in solid angle is a density
// ∝ g(p) = 2 cos θ f on the disk. The paper's map (dA = cos θ dω) needs g = f instead, which is
// unbounded at the rim for Ward, Ward–Dür, Minnaert k < 1 and Beard–Maxwell; with this map
// g stays bounded (f·cos is finite for all of them) and no rejection bound is ever infinite.
#pragma once

#include <cmath>

#include "brdfbake/vec.h"

namespace brdfbake {

// Direction of the upper hemisphere for the disk point (px, py), |p| <= 1.
inline Dir disk_to_direction(double px, double py) {
  const double s2 = px * px + py * py;
  const double k = std::sqrt(std::fmax(0.0, 2.0 - s2));
  return {px * k, py * k, 1.0 - s2};
}

// Disk point of a unit direction with z >= 0.
inline void direction_to_disk(const Dir& w, double* px, double* py) {
  const double k = 1.0 / std::sqrt(1.0 + std::fmax(0.0, w.z));
  *px = w.x * k;
  *py = w.y * k;
}

}  // namespace brdfbake
