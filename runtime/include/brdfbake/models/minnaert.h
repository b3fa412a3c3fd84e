// Minnaert 1941: f = rho/π (ci co)^(k−1). k = 1 is Lambert; k < 1 grows without bound at the
// horizon; on the equal-area disk the sampled 2 ci f ∝ ci^k stays bounded for every k ≥ 0.
// rho is a scale, not a reflectance: the albedo is 2 rho co^(k−1)/(k + 1), rho itself only at
// k = 1 (rho 1, k 0.7: 1.18 at normal incidence, 2.45 at 85°), so the model conserves energy
// only where that stays ≤ 1.
// Coefficients: [rho, k].
#pragma once
#include <cmath>
#include <cstddef>
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Minnaert {
  static constexpr std::size_t kCoefficients = 2;
  // f is affine in these coefficients taken together (rho): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b1;
  double rho = 0.8, k = 0.8;

  bool load(const double* c) {
    rho = c[0], k = c[1];
    return k >= 0;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    return rho * kInvPi * std::pow(wi.z * wo.z, k - 1);
  }
};

}  // namespace brdfbake::models
