// Ashikhmin–Shirley 2000 (tangent = x):
//   specular sqrt((nu+1)(nv+1))/(8π) · F_s(rs, cd) · ch^e / (cd · max(ci, co)),
//   e = (nu hx² + nv hy²)/(1 − ch²), h = normalize(wi + wo), cd = h·wi;
//   diffuse 28/(23π) rd (1 − rs)(1 − (1 − ci/2)^5)(1 − (1 − co/2)^5).
// At h = n, ch^e = 1 whatever e: the 0/0 of e is never evaluated.
// Coefficients: [rd, rs, nu, nv].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include "brdfbake/models/fresnel.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct AshikhminShirley {
  static constexpr std::size_t kCoefficients = 4;
  // f is affine in these coefficients taken together (rd): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b1;
  double rd = 0.5, rs = 0.1, nu = 100, nv = 100, norm = 0;

  bool load(const double* c) {
    rd = c[0], rs = c[1], nu = c[2], nv = c[3];
    norm = std::sqrt((nu + 1) * (nv + 1)) / (8 * kPi);
    return nu >= 0 && nv >= 0;
  }
  bool anisotropic() const { return nu != nv; }
  bool mirror_y() const { return true; }  // h.y enters squared
  // One exponent above kCrestExponent and the other at most a quarter of it: the lobe is a crest
  // along h.y = 0 (nv the larger) or h.x = 0, as Ward's below Ward::kCrestAlpha (e ≈ 2/α²):
  // nu 1, nv 10⁶ had probes 9 600× over a leaf bound at 87°. With 2·10⁴ here (Ward's old 0.01),
  // random materials with the larger exponent in [2 000, 20 000] (48 probes a leaf) had a leaf
  // bound under g in 3 of 150 (the larger 1.1·10⁴–1.7·10⁴: 0.6–12 %); with 2·10³, none of 450
  // (150 of them with the larger in [10³, 2·10³], treated as before).
  static constexpr double kCrestExponent = 2e3;
  bool crest_axis(double* axis) const {
    const double lo = std::min(nu, nv), hi = std::max(nu, nv);
    if (axis != nullptr) axis[0] = nv > nu ? 0 : 1, axis[1] = nv > nu ? 1 : 0;
    return hi > kCrestExponent && hi >= 4 * lo;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    const Dir h = normalize(wi + wo);
    const double cd = std::max(dot(h, wi), 1e-12);
    const double sin2 = h.x * h.x + h.y * h.y;
    double lobe = 1.0;
    if (sin2 > 0) {
      const double e = nu == nv ? nu : (nu * h.x * h.x + nv * h.y * h.y) / sin2;
      lobe = std::pow(h.z, e);
    }
    const double spec = norm * fresnel_schlick(rs, cd) * lobe / (cd * std::max(ci, co));
    auto p5 = [](double x) { const double x2 = x * x; return x2 * x2 * x; };
    const double diff = 28.0 / (23.0 * kPi) * rd * (1 - rs) * (1 - p5(1 - 0.5 * ci)) * (1 - p5(1 - 0.5 * co));
    return spec + diff;
  }
};

}  // namespace brdfbake::models
