// The nearest stored azimuth to a direction's, for SliceChoice::nearest on a material whose f
// repeats every half turn and mirrors about its axis at azimuth `origin` (every anisotropic
// model here), without an angle. Its slices lie at φ_j = origin + j·Δ, Δ = (π/2)/(n − 1):
// (x, y) is turned by −origin into (a, b); a half turn, a symmetry, brings b ≥ 0; where a < 0
// the mirror image across the axis serves it, at the angle α = atan2(b, |a|) ∈ [0, π/2] either
// way. j counts the midpoints m_k = (k + ½)Δ below α: α > m_k ⇔ b cos m_k > |a| sin m_k. The
// general path (an arctangent, then the period reduced) lies on the way to the first leaf
// (docs/performance.md).
#pragma once

#include <cmath>
#include <vector>

namespace brdfbake::detail {

class NearestAzimuth {
 public:
  void build(double origin, int stored);  // stored ≥ 2
  // Index of the nearest stored azimuth for the direction (x, y, ·); *mirrored says whether
  // it serves the direction's mirror image across the axis.
  int operator()(double x, double y, bool* mirrored) const {
    double a = x, b = y;  // an axis at azimuth 0 (every model's tangent x) needs no turn
    if (turned_) a = x * cos_ + y * sin_, b = y * cos_ - x * sin_;
    const double turn = std::copysign(1.0, b);  // the half turn where b < 0, without a branch
    a *= turn, b *= turn;
    *mirrored = a < 0;
    a = std::fabs(a);
    int j = 0;
    for (const Midpoint& m : midpoints_) j += b * m.cos > a * m.sin;
    return j;
  }

 private:
  struct Midpoint {
    double cos, sin;
  };
  double cos_ = 1, sin_ = 0;
  bool turned_ = false;  // origin ≠ 0
  std::vector<Midpoint> midpoints_;
};

}  // namespace brdfbake::detail
