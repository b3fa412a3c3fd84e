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
// The series is summed term by term (running Poisson term, no factorials, until past the peak
// with terms below 1e-7 of the sum) for g < 25, and above by every s-th term (see
// series_by_stride), which agrees with the full sum to ~1e-10 at any g. Lengths: σ and τ in µm,
// λ converted from nm.
// Coefficients: [sigma_um, tau_um, lambda_nm, n, k, a].
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/fresnel.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Htsg {
  static constexpr std::size_t kCoefficients = 6;
  static constexpr double kStrideFrom = 25;  // series: term by term below, every s-th term above
  double sigma = 0.18, tau = 3, lambda = 0.55, n = 1.5, k = 0, a = 0;
  double wavenumber = 0, d_norm = 0, v_scale = 0;

  bool load(const double* c) {
    sigma = c[0], tau = c[1], lambda = c[2] * 1e-3, n = c[3], k = c[4], a = c[5];
    wavenumber = 2 * kPi / lambda;
    d_norm = kPi * kPi * tau * tau / (4 * lambda * lambda);
    v_scale = wavenumber * wavenumber * tau * tau / 4;
    return sigma >= 0 && tau > 0 && lambda > 0;
  }

  // What one direction of cosine c contributes: its shadowing S1 and its K(tan θ) of the σ0
  // equation. Both read erfc(q) at q = τ cot θ / (2σ): one erfc serves both.
  struct Side {
    double shadow = 1, k = 0;
  };
  Side side(double c) const {
    if (c >= 1) return {};
    const double t = std::sqrt(1 - c * c) / c;  // tan θ
    if (!(t > 0)) return {};
    const double q = tau / (2 * sigma * t), e = std::erfc(q);
    const double lambda_q = 0.5 * (exp_nonpositive(-q * q) / (std::sqrt(kPi) * q) - e);
    return {(1 - 0.5 * e) / (lambda_q + 1), t * e};
  }
  // σ0 = σ / sqrt(1 + x²), x e^{x²/2} = (K(tan θi) + K(tan θo)) / √(8π).
  double effective_roughness(const Side& i, const Side& o) const {
    const double rhs = (i.k + o.k) / std::sqrt(8 * kPi);
    if (!(rhs > 0)) return sigma;
    double x = rhs <= 1 ? rhs : std::sqrt(2 * std::log(rhs));
    for (int step = 0; step < 40; ++step) {  // x e^{x²/2} is convex and increasing: Newton converges
      // Newton's step (x e − rhs) / ((1 + x²) e) with e = e^{x²/2}, written with 1/e.
      const double dx = (x - rhs * exp_nonpositive(-0.5 * x * x)) / (1 + x * x);
      x -= dx;
      if (std::fabs(dx) <= 1e-13 * (1 + x)) break;
    }
    return sigma / std::sqrt(1 + x * x);
  }
  // Σ_{m≥1} e^{−g} g^m / (m!·m) · e^{−w/m}.
  static double series(double g, double w) {
    // Every term is below e^−700 (Chernoff: ln P(m; g) ≤ −δ²/(2(g + δ/3)), δ = m − g ≥ 0, and
    // e^{−w/m} for the rest): the sum is 0 in double precision.
    if (w > 700 * (g + 40 * std::sqrt(g) + 500)) return 0.0;
    return g < kStrideFrom ? series_by_term(g, w) : series_by_stride(g, w);
  }

  // Term by term with the running Poisson term (no factorials), from m = ⌊g⌋ both ways until
  // the terms, falling away from the peak (in [g − 2, x_up], see series_by_stride), are below
  // 1e-7 of the sum: where w is large the small-m terms, all but 0, are skipped.
  static double series_by_term(double g, double w) {
    const int first = std::max(1, static_cast<int>(g));
    const double x_up = 0.5 * (g + std::sqrt(g * g + 4 * w)), x_low = g - 2;
    const double poisson = exp_nonpositive(-g + first * std::log(g) - log_factorial(double(first)));  // e^{−g} g^m / m!
    const double inv_g = 1 / g;
    double sum = 0, term = poisson;
    for (int m = first; m < 1000; ++m) {
      const double inv_m = reciprocal(m);
      const double t = term * inv_m * exp_nonpositive(-w * inv_m);
      sum += t;
      if (m > x_up && t <= 1e-7 * sum) break;
      term *= g * reciprocal(m + 1);
    }
    term = poisson;
    for (int m = first - 1; m >= 1; --m) {
      term *= (m + 1) * inv_g;
      const double inv_m = reciprocal(m);
      const double t = term * inv_m * exp_nonpositive(-w * inv_m);
      sum += t;
      if (m < x_low && t <= 1e-7 * sum) break;
    }
    return sum;
  }

  // For g ≥ kStrideFrom the summand F(m) = e^{−g} g^m e^{−w/m} / (m!·m), continued to real m,
  // is a log-concave bump of width σ ≥ (1/g + 2w/g³)^(−1/2) ≥ 5, negligible at m = 1 (below 5e-9
  // of its peak). The sum over the integers is the trapezoid rule of ∫F with step 1, and by
  // Poisson summation the rule with step s differs from ∫F by ~2 e^(−2π²σ²/s²): with s ≤ σ/1.1
  // that is below 1e-10, so every s-th term times s gives the same sum with about 20
  // exponentials whatever g (term by term needs ~14√g). The nodes run from ⌊g⌋ both ways until
  // the terms, falling away from the peak, are below 1e-10 of the sum. The peak lies in [g − 2, x_up]:
  // for m < g − 2 the terms grow with m, beyond x_up = (g + √(g² + 4w))/2 they fall.
  static double series_by_stride(double g, double w) {
    // m is an integer held in a double: g may exceed the range of int.
    const double width = 1 / std::sqrt(1 / g + 2 * w / (g * g * g));
    const double step = std::max(1.0, std::floor(width / 1.1)), log_g = std::log(g);
    const double x_up = 0.5 * (g + std::sqrt(g * g + 4 * w)), x_low = g - 2;
    auto term = [&](double m) {
      const double inv_m = 1 / m;
      return exp_nonpositive(m * log_g - g - log_factorial(m) - w * inv_m) * inv_m;  // ln of a Poisson term ≤ 0
    };
    const double first = std::floor(g);
    double sum = 0;
    for (double m = first;; m += step) {
      const double t = term(m);
      sum += t;
      if (m > x_up && t <= 1e-10 * sum) break;
    }
    for (double m = first - step; m >= 1; m -= step) {
      const double t = term(m);
      sum += t;
      if (m < x_low && t <= 1e-10 * sum) break;
    }
    return sum * step;
  }
  // 1/m for 1 ≤ m ≤ 1000 from a table built once (the term-by-term sum's divisions).
  static double reciprocal(int m) {
    static const std::array<double, 1001> table = [] {
      std::array<double, 1001> t{};
      for (std::size_t i = 1; i < t.size(); ++i) t[i] = 1.0 / double(i);
      return t;
    }();
    return table[static_cast<std::size_t>(m)];
  }
  // ln m! of an integer m ≥ 0: from a table built once for m < 4096, by Stirling's series
  // beyond (error < 1e-25).
  static double log_factorial(double m) {
    static const std::array<double, 4096> table = [] {
      std::array<double, 4096> t{};
      for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] + std::log(double(i));
      return t;
    }();
    if (m < double(table.size())) return table[static_cast<std::size_t>(m)];
    const double x = m, r = 1 / (x * x);
    return x * std::log(x) - x + 0.5 * std::log(2 * kPi * x) + (1 - r * (1.0 / 30 - r / 105)) / (12 * x);
  }
  // What wo contributes by itself: its Side (one erfc and one exp of every evaluation).
  struct Incident {
    Side side_o;
  };
  Incident incident(const Dir& wo) const { return {side(wo.z)}; }
  double eval(const Dir& wi, const Dir& wo) const { return eval(wi, wo, incident(wo)); }
  double eval(const Dir& wi, const Dir& wo, const Incident& in) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    double f = a * kInvPi;
    if (sigma == 0) return f;
    const Dir v = wi + wo;
    const double cd = std::sqrt(std::max(0.0, 0.5 * (1 + dot(wi, wo))));
    const double geometry = dot(v, v) / v.z;
    const Side side_i = side(ci), &side_o = in.side_o;
    const double s0 = effective_roughness(side_i, side_o);
    const double kg = wavenumber * s0 * (ci + co);
    const double d = d_norm * series(kg * kg, v_scale * (v.x * v.x + v.y * v.y));
    f += fresnel_complex(cd, n, k) * side_i.shadow * side_o.shadow * geometry * geometry * d / (kPi * ci * co);
    return f;
  }
};

}  // namespace brdfbake::models
