// Exact geometry of axis-aligned rectangles against the unit disk.
#pragma once

#include <algorithm>
#include <cmath>

namespace brdfbake::compiler {

// Area of {0 <= u <= x, 0 <= v <= y, u² + v² <= 1} for x, y >= 0.
inline double quadrant_disk_area(double x, double y) {
  x = std::min(x, 1.0);
  y = std::min(y, 1.0);
  if (x * x + y * y <= 1.0) return x * y;
  // Columns u in [0, u0] are cut by the rectangle's top (height y), u in [u0, x] by the circle.
  const double u0 = std::sqrt(std::max(0.0, 1.0 - y * y));
  auto circle_primitive = [](double u) { return 0.5 * (u * std::sqrt(std::max(0.0, 1.0 - u * u)) + std::asin(u)); };
  return y * u0 + circle_primitive(x) - circle_primitive(u0);
}

// Signed cumulative area from the origin: the rectangle area follows by inclusion–exclusion.
inline double signed_disk_area(double x, double y) {
  const double a = quadrant_disk_area(std::fabs(x), std::fabs(y));
  return ((x < 0) != (y < 0)) ? -a : a;
}

// Area of [x0, x1] × [y0, y1] ∩ unit disk.
inline double rect_disk_area(double x0, double y0, double x1, double y1) {
  return signed_disk_area(x1, y1) - signed_disk_area(x0, y1) - signed_disk_area(x1, y0) + signed_disk_area(x0, y0);
}

// Bounding box of [x0, x1] × [y0, y1] ∩ unit disk (§3.8's fitted rejection rectangle).
// Returns false when the intersection is empty.
inline bool fit_rect_to_disk(double x0, double y0, double x1, double y1, double* fx0, double* fy0, double* fx1,
                             double* fy1) {
  // The widest chord of the disk inside the rectangle's rows is at the row nearest the centre.
  const double y_near = (y0 <= 0 && y1 >= 0) ? 0.0 : std::min(std::fabs(y0), std::fabs(y1));
  const double x_near = (x0 <= 0 && x1 >= 0) ? 0.0 : std::min(std::fabs(x0), std::fabs(x1));
  if (x_near * x_near + y_near * y_near >= 1.0) return false;
  const double half_w = std::sqrt(1.0 - y_near * y_near), half_h = std::sqrt(1.0 - x_near * x_near);
  *fx0 = std::max(x0, -half_w);
  *fx1 = std::min(x1, half_w);
  *fy0 = std::max(y0, -half_h);
  *fy1 = std::min(y1, half_h);
  return *fx0 < *fx1 && *fy0 < *fy1;
}

}  // namespace brdfbake::compiler
