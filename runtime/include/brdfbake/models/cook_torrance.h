// Cook–Torrance 1982 in the normalisation of Walter et al. 2007: f = kd/π + ks · F(cd) D(h) G /
// (4 ci co), with the Beckmann D = exp(−tan²θh/m²)/(π m² cos⁴θh) of roughness m, which
// integrates to 1 over projected half vectors. The 1982 paper writes F D G/(π ci co) with a D
// without π, which is 4× this; this form keeps ks 1, f0 1 at an albedo ≤ 1 (tests/energy_test.cpp).
// V-cavity G = min(1, 2 ch co/cd, 2 ch ci/cd), F the unpolarised dielectric Fresnel of index
// eta, or Schlick's F_s(f0, cd) when f0 was given.
// Coefficients: [kd, ks, m, eta, f0, use_f0 (0 or 1)].
#pragma once
#include <cstddef>
#include <algorithm>
#include <cmath>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/fresnel.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct CookTorrance {
  double kd = 0.2, ks = 0.8, m = 0.2, eta = 1.5, f0 = 0.04;
  bool use_f0 = false;
  static constexpr std::size_t kCoefficients = 6;
  // f is affine in these coefficients taken together (kd, ks): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b11;
  bool load(const double* c) {
    kd = c[0], ks = c[1], m = c[2], eta = c[3], f0 = c[4], use_f0 = c[5] != 0;
    return m > 0;
  }

  double eval(const Dir& wi, const Dir& wo) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    const Dir h = normalize(wi + wo);
    const double ch = h.z, cd = std::max(dot(h, wi), 1e-12);
    const double ch2 = ch * ch, m2 = m * m;
    const double d = exp_or_zero((ch2 - 1) / (m2 * ch2)) / (kPi * m2 * ch2 * ch2);
    // G / (ci co) taken term by term so that it stays finite as ci or co go to 0:
    // min(1, a co, a ci) / (ci co) = min(1/(ci co), a/ci, a/co) with a = 2 ch / cd.
    const double a = 2 * ch / cd;
    const double g_over = std::min({1.0 / (ci * co), a / ci, a / co});
    const double fr = use_f0 ? fresnel_schlick(f0, cd) : fresnel_dielectric(cd, eta);
    return kd * kInvPi + ks * fr * d * g_over * 0.25;
  }
};

}  // namespace brdfbake::models
