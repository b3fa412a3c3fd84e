// Beard–Maxwell 1973 in the Westlund–Meyer form, with h = normalize(wi + wo),
// θN = angle(n, h), β = angle(wi, h):
//   f = R(β)/R(0) · rho_fs · exp(−(θN/σ)²) · cos²θN / (ci co) · SO + rho_d + 2 rho_v / (ci + co),
//   SO = (1 + (θN/Ω) e^(−2β/τ)) / (1 + θN/Ω)  (SO = 1 when τ = 0), angles in degrees,
// R the unpolarised Fresnel reflectance of n − ik. The facet term grows as 1/(ci co) at the
// horizon; sampled on the equal-area disk (2 ci f) it stays bounded for every co > 0.
// Coefficients: [n, k, rho_fs, sigma_deg, tau_deg, omega_deg, rho_d, rho_v].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/fresnel.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct BeardMaxwell {
  static constexpr std::size_t kCoefficients = 8;
  double n = 1.5, k = 0, rho_fs = 1, sigma = 10, tau = 0, omega = 1, rho_d = 0.5, rho_v = 0.2, inv_r0 = 25;

  bool load(const double* c) {
    n = c[0], k = c[1], rho_fs = c[2], sigma = c[3], tau = c[4], omega = c[5], rho_d = c[6], rho_v = c[7];
    const double r0 = fresnel_complex(1.0, n, k);
    inv_r0 = r0 > 0 ? 1 / r0 : 0;
    return r0 > 1e-12 && sigma > 0 && omega > 0 && tau >= 0;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    constexpr double kDeg = 180 / kPi;
    const Dir h = normalize(wi + wo);
    const double cd = std::clamp(dot(h, wi), 0.0, 1.0);
    const double theta_n = std::acos(std::min(h.z, 1.0)) * kDeg;
    const double ratio = theta_n / sigma;
    double so = 1;
    if (tau > 0) {
      const double beta = std::acos(cd) * kDeg;
      so = (1 + theta_n / omega * std::exp(-2 * beta / tau)) / (1 + theta_n / omega);
    }
    const double facet = fresnel_complex(cd, n, k) * inv_r0 * rho_fs * exp_or_zero(-ratio * ratio) * h.z * h.z / (ci * co) * so;
    return facet + rho_d + 2 * rho_v / (ci + co);
  }
};

}  // namespace brdfbake::models
