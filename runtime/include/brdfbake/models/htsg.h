// He–Torrance–Sillion–Greenberg 1991: the directional-diffuse term plus a uniform diffuse a/π
// (the coherent mirror term is a Dirac and not part of f here):
//   f = F(cd) S G D / (π ci co) + a/π,   cd = cos of half the angle between wi and wo,
//   F  unpolarised Fresnel of n − ik,
//   S  = S1(ci) S1(co), Smith-like shadowing of the Gaussian surface (Eq. 24–25 with the
//        errata's exp factor): S1 = (1 − erfc(q)/2) / (Λ + 1), q = τ cot θ / (2σ),
//        Λ = (e^(−q²)/(√π q) − erfc(q)) / 2,
//   G  = (|v|² / v_z)², v = wi + wo (Eq. 76 for unpolarised light: its polarisation bracket
//        is |ki × kr|⁴ over |ki × kr|⁴),
//   D  = (π² τ² / (4λ²)) Σ_{m≥1} e^(−g) g^m / (m!·m) · exp(−v_xy² τ² / (4m)), with v_xy the
//        tangential part of k(wi + wo), k = 2π/λ (the dimensionally consistent reading),
//   g  = (k σ0 (ci + co))², σ0 = σ / sqrt(1 + x²), x e^(x²/2) = (K(tan θi) + K(tan θo)) / √(8π),
//        K(t) = t erfc(τ / (2σt)), solved by Newton's method (Eq. 80–83).
// The series keeps the running Poisson term (no factorials) from m ≈ g − 7√g up and stops
// once past the peak with terms below 1e-7 of the sum; above g = 100 its mean-value limit
// e^(−v_xy²τ²/(4g))/g (with the second-order Poisson correction) is used, which agrees there
// to ~1e-5. Lengths: σ and τ in µm, λ converted from nm.
// Coefficients: [sigma_um, tau_um, lambda_nm, n, k, a].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/fresnel.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Htsg {
  static constexpr std::size_t kCoefficients = 6;
  static constexpr double kSeriesLimit = 100;
  double sigma = 0.18, tau = 3, lambda = 0.55, n = 1.5, k = 0, a = 0;
  double wavenumber = 0, d_norm = 0, v_scale = 0;

  bool load(const double* c) {
    sigma = c[0], tau = c[1], lambda = c[2] * 1e-3, n = c[3], k = c[4], a = c[5];
    wavenumber = 2 * kPi / lambda;
    d_norm = kPi * kPi * tau * tau / (4 * lambda * lambda);
    v_scale = wavenumber * wavenumber * tau * tau / 4;
    return sigma >= 0 && tau > 0 && lambda > 0;
  }

  double shadow1(double c) const {
    if (sigma == 0 || c >= 1) return 1.0;
    const double q = tau * c / (std::sqrt(1 - c * c) * 2 * sigma);
    const double e = std::erfc(q);
    const double lambda_q = 0.5 * (std::exp(-q * q) / (std::sqrt(kPi) * q) - e);
    return (1 - 0.5 * e) / (lambda_q + 1);
  }
  double effective_roughness(double ci, double co) const {
    auto big_k = [&](double c) {
      const double t = std::sqrt(1 - c * c) / c;
      return t > 0 ? t * std::erfc(tau / (2 * sigma * t)) : 0.0;
    };
    const double rhs = (big_k(ci) + big_k(co)) / std::sqrt(8 * kPi);
    if (!(rhs > 0)) return sigma;
    double x = rhs <= 1 ? rhs : std::sqrt(2 * std::log(rhs));
    for (int step = 0; step < 40; ++step) {  // x e^{x²/2} is convex and increasing: Newton converges
      const double e = std::exp(0.5 * x * x);
      const double dx = (x * e - rhs) / ((1 + x * x) * e);
      x -= dx;
      if (std::fabs(dx) <= 1e-13 * (1 + x)) break;
    }
    return sigma / std::sqrt(1 + x * x);
  }
  // Σ_{m≥1} e^{−g} g^m / (m!·m) · e^{−w/m}.
  static double series(double g, double w) {
    if (g > kSeriesLimit) {
      // E[h(M)] for M ~ Poisson(g), h(m) = e^{−w/m}/m, to second order: h(g) + g h''(g)/2.
      const double h = std::exp(-w / g) / g;
      const double h2 = h * (2 / (g * g) - 4 * w / (g * g * g) + w * w / (g * g * g * g));
      return h + 0.5 * g * h2;
    }
    int m = std::max(1, static_cast<int>(g - 7 * std::sqrt(g)));
    double term = std::exp(-g + m * std::log(g) - std::lgamma(m + 1.0));  // e^{−g} g^m / m!
    double sum = 0;
    for (; m < 1000; ++m) {
      const double t = term / m * std::exp(-w / m);
      sum += t;
      if (m > g && t < 1e-7 * sum) break;
      term *= g / (m + 1);
    }
    return sum;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    double f = a * kInvPi;
    if (sigma == 0) return f;
    const Dir v = wi + wo;
    const double cd = std::sqrt(std::max(0.0, 0.5 * (1 + dot(wi, wo))));
    const double geometry = dot(v, v) / v.z;
    const double s0 = effective_roughness(ci, co);
    const double kg = wavenumber * s0 * (ci + co);
    const double d = d_norm * series(kg * kg, v_scale * (v.x * v.x + v.y * v.y));
    f += fresnel_complex(cd, n, k) * shadow1(ci) * shadow1(co) * geometry * geometry * d / (kPi * ci * co);
    return f;
  }
};

}  // namespace brdfbake::models
