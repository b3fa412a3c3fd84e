// The maps between the hemisphere and the unit disk the quadtrees live on.
//
// projected (the paper's): p = (x, y), z = sqrt(1 − |p|²). Area on the disk is projected solid
//   angle, dA = cos θ dω, so a density ∝ f on the disk is ∝ f·cos in solid angle: g = f.
// equal_area (Lambert azimuthal): p = (x, y) / sqrt(1 + z), z = 1 − |p|², (x, y) = p·sqrt(2 − |p|²).
//   Area is solid angle / 2, dω = 2 dA, so the disk function is g = 2 cos θ f. Used where f is
//   unbounded at the rim (Ward: f ~ 1/sqrt(cos θ)): g = 2 cos θ f stays bounded there, so no
//   rejection bound is ever infinite.
// Either way the solid-angle density of samples drawn ∝ g is f·cos θ / ∫ f cos dω.
#pragma once

#include <algorithm>
#include <cmath>

#include "brdfbake/vec.h"

namespace brdfbake {

enum class DiskMap : unsigned char { projected = 0, equal_area = 1 };

// Direction of the upper hemisphere for the disk point (px, py), |p| <= 1.
inline Dir disk_to_direction(DiskMap map, double px, double py) {
  const double s2 = px * px + py * py;
  if (map == DiskMap::projected) return {px, py, std::sqrt(std::max(0.0, 1.0 - s2))};
  const double k = std::sqrt(std::max(0.0, 2.0 - s2));
  return {px * k, py * k, 1.0 - s2};
}

// The disk function g at direction d for f = f_r(d, wo) (see above).
inline double disk_function_value(DiskMap map, const Dir& d, double f) {
  return map == DiskMap::projected ? f : 2.0 * d.z * f;
}

// Disk point of a unit direction with z >= 0.
inline void direction_to_disk(DiskMap map, const Dir& w, double* px, double* py) {
  const double k = map == DiskMap::projected ? 1.0 : 1.0 / std::sqrt(1.0 + std::max(0.0, w.z));
  *px = w.x * k;
  *py = w.y * k;
}

}  // namespace brdfbake
