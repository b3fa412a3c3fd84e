// Lafortune 1997 generalised cosine lobes:
//   f = rho_d/π + Σ_lobes rho_s · max(0, cx wi.x wo.x + cy wi.y wo.y + cz wi.z wo.z)^n.
// Coefficients: [rho_d, lobe count L, then per lobe cx, cy, cz, n, rho_s]; the lobes are
// read in place (borrowed from the coefficient array, like merl's table).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/elementary.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Lafortune {
  static constexpr std::size_t kLobeCoefficients = 5;
  double rho_d = 0.1;
  const double* lobes = nullptr;
  std::size_t lobe_count = 0;

  // Coefficients of one channel block starting at c (0 when the count is malformed).
  static std::size_t block_size(const double* c, std::size_t n) {
    if (n < 2 || !(c[1] >= 0) || c[1] != std::floor(c[1]) || c[1] > 1e6) return 0;
    return 2 + kLobeCoefficients * static_cast<std::size_t>(c[1]);
  }
  bool load(const double* c) {
    rho_d = c[0];
    lobe_count = static_cast<std::size_t>(c[1]);
    lobes = c + 2;
    for (std::size_t i = 0; i < lobe_count; ++i)
      if (!(lobes[i * kLobeCoefficients + 3] >= 0)) return false;
    return true;
  }
  bool mirror_y() const { return true; }  // wi.y and wo.y enter as their product
  bool anisotropic() const {
    for (std::size_t i = 0; i < lobe_count; ++i)
      if (lobes[i * kLobeCoefficients] != lobes[i * kLobeCoefficients + 1]) return true;
    return false;
  }
  // A lobe with cz < 0 is cut off above a band along the horizon (wi·c·wo > 0 only where
  // wi.z is small), which can be thinner than any grid: the bake bounds f there with
  // horizon_sup instead of sampling it.
  bool hugs_horizon() const {
    for (std::size_t i = 0; i < lobe_count; ++i) {
      const double* l = lobes + i * kLobeCoefficients;
      if (l[2] < 0 && l[4] > 0 && (l[0] != 0 || l[1] != 0)) return true;
    }
    return false;
  }
  // An upper bound of f over the wi of azimuth in [phi0, phi1] (phi1 − phi0 ≤ π) and cos θ in
  // [z0, z1] ⊂ [0, 1]: the diffuse term plus every lobe's exact sup there (below).
  double horizon_sup(const Dir& wo, double phi0, double phi1, double z0, double z1) const {
    double f = rho_d * kInvPi;
    for (std::size_t i = 0; i < lobe_count; ++i) {
      const double* l = lobes + i * kLobeCoefficients;
      const double d = lobe_sup(l[0] * wo.x, l[1] * wo.y, l[2] * wo.z, phi0, phi1, z0, z1);
      if (d > 0) f += l[4] * lobe_power(d, l[3]);
    }
    return f;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double px = wi.x * wo.x, py = wi.y * wo.y, pz = wi.z * wo.z;
    double f = rho_d * kInvPi;
    for (std::size_t i = 0; i < lobe_count; ++i) {
      const double* l = lobes + i * kLobeCoefficients;
      const double d = l[0] * px + l[1] * py + l[2] * pz;
      if (d > 0) f += l[4] * lobe_power(d, l[3]);  // lobes are borrowed: no LobePower kept
    }
    return f;
  }

 private:
  // The sup of v·wi over the box: with wi = (s cos φ, s sin φ, z), s = √(1 − z²), and the
  // horizontal part of v of length R at azimuth ψ, v·wi = s R cos(φ − ψ) + vz z. For each z the
  // φ part peaks at the same φ (s, R ≥ 0): cos is 1 if ψ lies in the arc, else its larger end.
  // Then K s(z) + vz z with K = R max cos: concave in z for K ≥ 0 (s is), so its max is at the
  // circle's stationary point z = vz / √(K² + vz²) clamped to [z0, z1]; convex for K < 0, so at
  // an end.
  static double lobe_sup(double vx, double vy, double vz, double phi0, double phi1, double z0, double z1) {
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
};

}  // namespace brdfbake::models
