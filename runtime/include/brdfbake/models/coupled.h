// Kelemen & Szirmay-Kalos 2001, coupled specular–matte:
//   specular F_s(f0, cd) D(h) / (4 cd²), Beckmann D of roughness m,
//   matte rd (1 − E(ci)) (1 − E(co)) / (π (1 − Ē)),
// E(c) the directional albedo of the specular part at cosine c and Ē = 2∫ E(c) c dc its
// cosine-weighted mean. E is tabulated when the material is baked (tabulate(), below) and
// stored with the coefficients, then read by interpolation: bake and runtime evaluate the same f.
// Coefficients: [rd, f0, roughness, Ē, E(c_0) … E(c_32)], c_j = (j/32)²: E changes fastest at
// grazing, where the nodes crowd.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/fresnel.h"
#include "brdfbake/models/gauss_legendre.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Coupled {
  static constexpr int kTable = 33;
  static constexpr std::size_t kCoefficients = 4 + kTable;
  // f is affine in these coefficients taken together (rd): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b1;
  double rd = 0.5, f0 = 0.05, m = 0.2, matte_scale = 0;
  double albedo[kTable] = {};

  bool load(const double* c) {
    rd = c[0], f0 = c[1], m = c[2];
    const double mean = c[3];
    for (int j = 0; j < kTable; ++j) albedo[j] = c[4 + j];
    matte_scale = rd * kInvPi / (1 - mean);
    return m > 0 && mean < 1;
  }
  double specular(const Dir& wi, const Dir& wo) const {
    const Dir h = normalize(wi + wo);
    const double ch2 = h.z * h.z, m2 = m * m, cd = std::max(dot(h, wi), 1e-12);
    const double d = exp_or_zero((ch2 - 1) / (m2 * ch2)) / (kPi * m2 * ch2 * ch2);
    return fresnel_schlick(f0, cd) * d / (4 * cd * cd);
  }
  double table(double c) const { return interpolate(albedo, std::sqrt(std::clamp(c, 0.0, 1.0))); }
  // E at t = sqrt(c) between the table's nodes t_j = j/32, by the cubic Hermite spline with
  // Catmull–Rom slopes (one-sided at the ends), clamped to [0, 1]. C¹: linear interpolation in c
  // kinked f at 32 elevations (the albedo's radial rule chased them: 17 k evaluations a slice,
  // and was 1.7e-5 off at 50°). Against E itself, c·|error| ≤ 2e-5 for f0 0.04…1, roughness
  // 0.01…0.8, where the linear table in c was off by up to 1.6e-3.
  static double interpolate(const double* e, double at) {
    const double x = std::clamp(at, 0.0, 1.0) * (kTable - 1);
    const int j = std::min(static_cast<int>(x), kTable - 2);
    const double t = x - j, t2 = t * t, t3 = t2 * t;
    const double m0 = j == 0 ? e[1] - e[0] : 0.5 * (e[j + 1] - e[j - 1]);
    const double m1 = j == kTable - 2 ? e[j + 1] - e[j] : 0.5 * (e[j + 2] - e[j]);
    const double v = (2 * t3 - 3 * t2 + 1) * e[j] + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * e[j + 1] + (t3 - t2) * m1;
    return std::clamp(v, 0.0, 1.0);
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    return specular(wi, wo) + matte_scale * (1 - table(wi.z)) * (1 - table(wo.z));
  }

  // Fills out[0] = Ē and out[1 …] = E(c_j) for f0 and roughness m.
  static void tabulate(double f0, double m, double* out) {
    for (int j = 0; j < kTable; ++j) {
      const double t = double(j) / (kTable - 1);
      out[1 + j] = specular_albedo(f0, m, std::max(t * t, 1e-4));
    }
    // Ē = 2 ∫ E(c) c dc = ∫ 4 t³ E(t²) dt of the interpolated E (what eval reads), 8 points a segment.
    double mean = 0;
    for (int j = 0; j + 1 < kTable; ++j)
      for (int q = 0; q < 8; ++q) {
        const double t = (j + 0.5 + 0.5 * kGauss8Nodes[q]) / (kTable - 1);
        mean += 4 * t * t * t * interpolate(out + 1, t) * kGauss8Weights[q] * 0.5 / (kTable - 1);
      }
    out[0] = mean;
  }
  // E(c) = ∫ F D ci / (cd ch) · D ch dω_h over the microfacet normals: with
  // tan²θh = −m² ln(1 − u) the measure D ch dω_h is du dφ / 2π, so E is a plain average of
  // F ci / (cd ch) over (u, φ) (Gauss–Legendre in u, trapezoid in the periodic φ). An albedo:
  // above 1 only by quadrature error.
  static double specular_albedo(double f0, double m, double c) {
    constexpr int kPanels = 16, kAzimuths = 128;
    const Dir wo{std::sqrt(1 - c * c), 0, c};
    double sum = 0;
    for (int p = 0; p < kPanels; ++p)
      for (int q = 0; q < 8; ++q) {
        const double u = (p + 0.5 + 0.5 * kGauss8Nodes[q]) / kPanels, wu = kGauss8Weights[q] * 0.5 / kPanels;
        const double t = m * std::sqrt(-std::log1p(-u));
        const double ch = 1 / std::sqrt(1 + t * t), sh = t * ch;
        for (int a = 0; a < kAzimuths; ++a) {
          const double phi = (a + 0.5) * 2 * kPi / kAzimuths;
          const Dir h{sh * std::cos(phi), sh * std::sin(phi), ch};
          const double cd = dot(h, wo);
          const double ci = 2 * cd * h.z - wo.z;
          if (cd <= 0 || ci <= 0) continue;
          sum += wu * fresnel_schlick(f0, cd) * ci / (cd * ch) / kAzimuths;
        }
      }
    return std::min(sum, 1.0);
  }
};

}  // namespace brdfbake::models
