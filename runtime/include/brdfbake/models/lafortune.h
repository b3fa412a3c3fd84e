// Lafortune 1997 generalised cosine lobes:
//   f = rho_d/π + Σ_lobes rho_s · max(0, cx wi.x wo.x + cy wi.y wo.y + cz wi.z wo.z)^n.
// Coefficients: [rho_d, lobe count L, then per lobe cx, cy, cz, n, rho_s]; the lobes are
// read in place (borrowed from the coefficient array, like merl's table).
#pragma once
#include <cmath>
#include <cstddef>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/polar_box.h"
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
  // An upper bound of f (times cos θi if times_cos) over the wi of azimuth in [phi0, phi1] and
  // cos θ in [z0, z1] (polar_box.h): the diffuse term plus every lobe's exact sup there.
  double horizon_sup(const Dir& wo, double phi0, double phi1, double z0, double z1, bool times_cos) const {
    double f = rho_d * kInvPi;
    for (std::size_t i = 0; i < lobe_count; ++i) {
      const double* l = lobes + i * kLobeCoefficients;
      const double d = linear_sup_over_polar_box(l[0] * wo.x, l[1] * wo.y, l[2] * wo.z, phi0, phi1, z0, z1);
      if (d > 0) f += l[4] * lobe_power(d, l[3]);
    }
    return times_cos ? f * z1 : f;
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

};

}  // namespace brdfbake::models
