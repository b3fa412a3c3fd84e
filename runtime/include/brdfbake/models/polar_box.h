// Sups over a polar box of directions wi: azimuth in [phi0, phi1] (phi1 − phi0 ≤ π) and cos θ
// in [z0, z1] ⊂ [0, 1]. Models whose lobes can hug the horizon bound f there with these
// (compiler::horizon_sup).
#pragma once
#include <algorithm>
#include <cmath>
#include "brdfbake/vec.h"

namespace brdfbake::models {

// The sup of v·wi over the box: with wi = (s cos φ, s sin φ, z), s = √(1 − z²), and the
// horizontal part of v of length R at azimuth ψ, v·wi = s R cos(φ − ψ) + vz z. For each z the
// φ part peaks at the same φ (s, R ≥ 0): cos is 1 if ψ lies in the arc, else its larger end.
// Then K s(z) + vz z with K = R max cos: concave in z for K ≥ 0 (s is), so its max is at the
// circle's stationary point z = vz / √(K² + vz²) clamped to [z0, z1]; convex for K < 0, so at
// an end.
inline double linear_sup_over_polar_box(double vx, double vy, double vz, double phi0, double phi1, double z0, double z1) {
  const double r = std::hypot(vx, vy), psi = std::atan2(vy, vx);
  const double into_arc = std::remainder(psi - phi0, 2 * kPi);  // ψ − φ0 in (−π, π]
  const double arc = phi1 - phi0;
  double c = 1.0;
  if (!(into_arc >= 0 && into_arc <= arc)) c = std::max(std::cos(into_arc), std::cos(into_arc - arc));
  const double k = r * c;
  auto at = [&](double z) { return k * std::sqrt(std::max(0.0, 1 - z * z)) + vz * z; };
  if (k < 0) return std::max(at(z0), at(z1));
  const double norm = std::hypot(k, vz);
  return at(norm > 0 ? std::clamp(vz / norm, z0, z1) : z0);
}

}  // namespace brdfbake::models
