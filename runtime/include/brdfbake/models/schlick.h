// Schlick 1994 (tangent = x). One layer of slope roughness r, isotropy p and Fresnel c:
//   D = Z(t) A(w) G(ci) G(co) / (4π ci co) + (1 − G(ci) G(co)) A(w) / π,
//   Z(t) = r / (1 + r t² − t²)²  (t = ch),   A(w) = sqrt(p / (p² − p² w² + w²))
//   (w = cos of h's azimuth to the tangent; at h = n, where that azimuth is undefined, w := 0,
//   the largest of its limits, so that f there is the sup of f around it),
//   G(v) = v / (r − r v + v),   S(u) = c + (1 − c)(1 − u)^5,  u = cd.
// single: f = S(cd) D;  double: f = S(cd) D + (1 − S(cd)) S2(cd) D2 (upper c, r, p over lower
// c2, r2, p2). G(v)/v = 1/(r − r v + v) is used directly: finite at the horizon.
// With p < 1, A(w) is a crest along w = 0 (h.x = 0) whose width shrinks to nothing at h = n:
// crest_axis() tells the bake where that crest lies, so that bounds look there.
// Coefficients: single [c, r, p]; double [c, r, p, c2, r2, p2].
#pragma once
#include <cmath>
#include <cstddef>
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct SchlickLayer {
  double c = 0.8, r = 0.2, p = 1;

  double fresnel(double u) const {
    const double m = 1 - u, m2 = m * m;
    return c + (1 - c) * m2 * m2 * m;
  }
  double directional(const Dir& h, double ci, double co) const {
    const double t2 = h.z * h.z;
    const double zq = 1 + r * t2 - t2;
    const double z = r / (zq * zq);
    double a = 1.0;
    if (p != 1) {
      const double s2 = h.x * h.x + h.y * h.y;
      const double w2 = s2 > 0 ? h.x * h.x / s2 : 0.0;
      a = std::sqrt(p / (p * p - p * p * w2 + w2));
    }
    const double gi = 1 / (r - r * ci + ci), go = 1 / (r - r * co + co);  // G(v) / v
    const double gg = gi * ci * go * co;
    return z * a * gi * go / (4 * kPi) + (1 - gg) * a * kInvPi;
  }
  bool valid() const { return r > 0 && p > 0; }
};

struct SchlickSingle {
  static constexpr std::size_t kCoefficients = 3;
  SchlickLayer upper;

  bool load(const double* k) {
    upper = {k[0], k[1], k[2]};
    return upper.valid();
  }
  bool anisotropic() const { return upper.p != 1; }
  bool mirror_y() const { return true; }  // w depends on h.y² only
  bool crest_axis(double* axis) const {  // the crest h.x = 0
    if (axis != nullptr) axis[0] = 1, axis[1] = 0;
    return anisotropic();
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const Dir h = normalize(wi + wo);
    return upper.fresnel(dot(h, wi)) * upper.directional(h, wi.z, wo.z);
  }
};

struct SchlickDouble {
  static constexpr std::size_t kCoefficients = 6;
  SchlickLayer upper, lower;

  bool load(const double* k) {
    upper = {k[0], k[1], k[2]};
    lower = {k[3], k[4], k[5]};
    return upper.valid() && lower.valid();
  }
  bool anisotropic() const { return upper.p != 1 || lower.p != 1; }
  bool mirror_y() const { return true; }  // w depends on h.y² only
  bool crest_axis(double* axis) const {  // the crest h.x = 0
    if (axis != nullptr) axis[0] = 1, axis[1] = 0;
    return anisotropic();
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const Dir h = normalize(wi + wo);
    const double cd = dot(h, wi), s = upper.fresnel(cd);
    return s * upper.directional(h, wi.z, wo.z) + (1 - s) * lower.fresnel(cd) * lower.directional(h, wi.z, wo.z);
  }
};

}  // namespace brdfbake::models
