// Strauss 1990, the shading model read as a BRDF. Not reciprocal: wo is the view direction
// (Strauss' V, the direction the renderer samples from) and wi the light direction (L).
//   f = d r_d color / π + max(0, reflect(wo)·wi)^h r_j C_s / ci,
//   d = 1 − m s, r_d = 1 − s³, r_n = 1 − r_d, h = 3 / (1 − s),
//   r_j = min(1, r_n + (r_n + 0.1) F(α) G(α) G(γ)),  C_s = 1 + m (1 − F(α)) (color − 1),
//   α = angle(n, wi), γ = angle(n, wo), with Strauss' F (k_f = 1.12) and G (k_g = 1.01) of
//   the angle over π/2. Smoothness s is clamped to 0.999 (h = 3000): s = 1 is a mirror.
// Coefficients: [color, smoothness, metalness].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/polar_box.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Strauss {
  static constexpr std::size_t kCoefficients = 3;
  static constexpr double kMaxSmoothness = 0.999;
  double color = 0.8, s = 0.7, m = 0.3, h = 10, rd = 0.657, rn = 0.343;

  bool load(const double* c) {
    color = c[0], s = std::min(c[1], kMaxSmoothness), m = c[2];
    h = 3 / (1 - s);
    rd = 1 - s * s * s;
    rn = 1 - rd;
    return c[1] >= 0;
  }
  double diffuse_term() const { return (1 - m * s) * rd * color * kInvPi; }
  static double angle_fraction(double cos_angle) { return std::acos(std::min(cos_angle, 1.0)) / (kPi / 2); }  // of π/2
  static double fresnel(double x) {
    constexpr double kf = 1.12;
    auto q = [](double v) { return 1 / (v * v); };
    return (q(x - kf) - q(kf)) / (q(1 - kf) - q(kf));
  }
  static double shadow(double x) {
    constexpr double kg = 1.01;
    auto q = [](double v) { return 1 / (v * v); };
    return (q(1 - kg) - q(x - kg)) / (q(1 - kg) - q(kg));
  }
  // F rises to 1 and G falls to 0 within the last degree of α, so the specular term times
  // cos θi peaks within ~0.2° of the horizon, between any grid's points (g 4.4 % over a leaf's
  // bound at 85.5°, smoothness 0.95): the bake bounds the rim cells with horizon_sup.
  bool hugs_horizon() const { return true; }
  // An upper bound of f (times cos θi if times_cos) over the wi of azimuth in [phi0, phi1] and
  // cos θi in [z0, z1]: the lobe's exact sup over the box (polar_box.h), times the sups of its
  // factors of α alone — F increases with α, G decreases, C_s increases with F — and 1/ci's
  // (unbounded at z0 = 0 without the cos θi; Strauss is only baked on the equal-area disk).
  double horizon_sup(const Dir& wo, double phi0, double phi1, double z0, double z1, bool times_cos) const {
    const double diffuse = diffuse_term();
    const Dir r = reflect_about_normal(wo);
    const double c = linear_sup_over_polar_box(r.x, r.y, r.z, phi0, phi1, z0, z1);
    double specular = 0;
    if (c > 0) {
      const double a_lo = angle_fraction(z1), a_hi = angle_fraction(z0), g = angle_fraction(wo.z), fa = fresnel(a_hi);
      const double rj = std::min(1.0, rn + (rn + 0.1) * fa * shadow(a_lo) * shadow(g));
      specular = std::pow(c, h) * rj * (1 + m * (1 - fa) * (color - 1));
    }
    return times_cos ? diffuse * z1 + specular : diffuse + specular / z0;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    const double diffuse = diffuse_term();
    const double c = dot(reflect_about_normal(wo), wi);
    if (c <= 0) return diffuse;
    const double a = angle_fraction(ci), g = angle_fraction(co);
    const double fa = fresnel(a);
    const double rj = std::min(1.0, rn + (rn + 0.1) * fa * shadow(a) * shadow(g));
    const double cs = 1 + m * (1 - fa) * (color - 1);
    return diffuse + std::pow(c, h) * rj * cs / ci;
  }
};

}  // namespace brdfbake::models
