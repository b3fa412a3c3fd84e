// Small value types of the public API: directions and RGB values.
#pragma once

#include <cmath>

namespace brdfbake {

// A direction or point in the local shading frame (z = normal), single precision as renderers
// hand them out.
struct Vec3 {
  float x = 0, y = 0, z = 0;
};

// A linear RGB value (a BRDF value or a sample weight).
struct Rgb {
  float r = 0, g = 0, b = 0;
};

// Rec. 709 luminance: what sampling follows for RGB materials.
inline double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
inline double luminance(const Rgb& c) { return luminance(c.r, c.g, c.b); }

// Double-precision vector used inside the evaluators.
struct Dir {
  double x = 0, y = 0, z = 0;
};
inline Dir to_dir(const Vec3& v) { return {v.x, v.y, v.z}; }
inline double dot(const Dir& a, const Dir& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Dir operator+(const Dir& a, const Dir& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Dir normalize(const Dir& a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0 ? Dir{a.x / l, a.y / l, a.z / l} : Dir{0, 0, 1};
}
// Mirror direction of `w` about the normal.
inline Dir reflect_about_normal(const Dir& w) { return {-w.x, -w.y, w.z}; }

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 1.0 / kPi;

}  // namespace brdfbake
