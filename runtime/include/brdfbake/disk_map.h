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

// The share of the rectangle [x0, x1] × [y0, y1] ⊂ [−1, 1]² inside the unit disk, exactly:
// by inclusion–exclusion over F(x, y) = ∫_0^x ∫_0^y [u² + v² < 1] dv du, odd in x and in y; for
// x, y ≥ 0 the area under min(y, sqrt(1 − u²)), flat up to the knee u = sqrt(1 − y²) and under
// the circle after it, where ∫ sqrt(1 − u²) du = (u sqrt(1 − u²) + asin u) / 2.
inline double rect_disk_share(double x0, double y0, double x1, double y1) {
  auto corner = [](double x, double y) {
    const double sign = (x < 0) != (y < 0) ? -1.0 : 1.0;
    x = std::min(std::fabs(x), 1.0), y = std::min(std::fabs(y), 1.0);
    const double knee = std::sqrt(std::max(0.0, 1 - y * y));
    if (x <= knee) return sign * x * y;
    auto under = [](double u) { return 0.5 * (u * std::sqrt(std::max(0.0, 1 - u * u)) + std::asin(u)); };
    return sign * (y * knee + under(x) - under(knee));
  };
  const double far_x = std::max(std::fabs(x0), std::fabs(x1)), far_y = std::max(std::fabs(y0), std::fabs(y1));
  if (far_x * far_x + far_y * far_y <= 1) return 1.0;  // all of it: no root
  const double inside = corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
  return std::clamp(inside / ((x1 - x0) * (y1 - y0)), 0.0, 1.0);
}

}  // namespace brdfbake
