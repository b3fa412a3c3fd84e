// Oren–Nayar 1994, the full model with the interreflection term:
//   f = rho/π [C1 + cosΔφ C2 tan β + (1 − |cosΔφ|) C3 tan((α+β)/2)]
//     + 0.17 rho²/π · σ²/(σ²+0.13) · [1 − cosΔφ (2β/π)²],
//   α = max(θi, θo), β = min(θi, θo), σ the slope deviation in radians,
//   C1 = 1 − σ²/(2(σ²+0.33)), C2 = 0.45 σ²/(σ²+0.09) · (sin α, or sin α − (2β/π)³ if cosΔφ < 0),
//   C3 = 0.125 σ²/(σ²+0.09) · (4αβ/π²)².
// cosΔφ := 0 when either direction is the normal (the azimuth is undefined there).
// For rough surfaces (σ ≳ 40°) the cosΔφ C2 tan β term drives the sum below zero at grazing
// backscatter (θi, θo > 80°, Δφ ≈ π); f is max(0, ·) there, as no BRDF is negative.
// Coefficients: [rho, sigma (radians)].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct OrenNayar {
  static constexpr std::size_t kCoefficients = 2;
  double rho = 0.9, c1 = 1, c2 = 0, c3 = 0, l2 = 0;

  bool load(const double* c) {
    rho = c[0];
    const double s2 = c[1] * c[1];
    c1 = 1 - 0.5 * s2 / (s2 + 0.33);
    c2 = 0.45 * s2 / (s2 + 0.09);
    c3 = 0.125 * s2 / (s2 + 0.09);
    l2 = 0.17 * rho * rho * kInvPi * s2 / (s2 + 0.13);
    return c[1] >= 0;
  }
  // What wo contributes by itself: the length of its tangential part and its elevation.
  struct Incident {
    double r, theta;
  };
  Incident incident(const Dir& wo) const {
    const double r = std::hypot(wo.x, wo.y);
    return {r, std::atan2(r, wo.z)};
  }
  double eval(const Dir& wi, const Dir& wo) const { return eval(wi, wo, incident(wo)); }
  double eval(const Dir& wi, const Dir& wo, const Incident& o) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double ri = std::hypot(wi.x, wi.y), ro = o.r;
    const double cos_dphi = (ri > 0 && ro > 0) ? std::clamp((wi.x * wo.x + wi.y * wo.y) / (ri * ro), -1.0, 1.0) : 0.0;
    const double ti = std::atan2(ri, wi.z), to = o.theta;
    const double alpha = std::max(ti, to), beta = std::min(ti, to);
    const double b2 = 2 * beta * kInvPi;
    const double k2 = c2 * (cos_dphi >= 0 ? std::sin(alpha) : std::sin(alpha) - b2 * b2 * b2);
    const double ab = 4 * alpha * beta * kInvPi * kInvPi;
    // tan β and tan((α+β)/2) stay finite: β ≤ α < π/2 above the horizon.
    const double l1 = rho * kInvPi *
                      (c1 + cos_dphi * k2 * std::tan(beta) + (1 - std::fabs(cos_dphi)) * c3 * ab * ab * std::tan(0.5 * (alpha + beta)));
    return std::max(0.0, l1 + l2 * (1 - cos_dphi * b2 * b2));
  }
};

}  // namespace brdfbake::models
