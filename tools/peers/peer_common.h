// What the peers of peer_sampler.h share (internal to tools/peers): float vector helpers, the
// weight of a sample from its density, and the elevation tables' conventions — a table per
// elevation θ_k = k·90°/K of wo at azimuth 0, the nearest serving each wo, turned onto wo's
// azimuth (isotropic materials).
#pragma once

#include <algorithm>
#include <cmath>

#include "brdfbake/runtime.h"
#include "peer_sampler.h"

namespace brdfbake::peers::detail {

constexpr float kPiF = float(kPi), kTwoPiF = float(2 * kPi), kInvPiF = float(kInvPi);

inline float dot3(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 scaled(const Vec3& a, float k) { return {a.x * k, a.y * k, a.z * k}; }
inline Vec3 plus(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 unit(const Vec3& a) { return scaled(a, 1 / std::sqrt(dot3(a, a))); }
// wo reflected about the unit vector h.
inline Vec3 reflect(const Vec3& wo, const Vec3& h) { return plus(scaled(h, 2 * dot3(wo, h)), scaled(wo, -1)); }

// A sample's weight from its density, with f from the material; not ok below the horizon or
// where the density vanishes.
inline PeerSample finish(const Material& m, const Vec3& wo, const Vec3& wi, float pdf) {
  PeerSample s;
  s.wi = wi;
  if (!(wi.z > 0) || !(pdf > 0)) return s;
  const Rgb f = m.eval(wo, wi);
  const float k = wi.z / pdf;
  s.pdf = pdf, s.weight = {f.r * k, f.g * k, f.b * k}, s.ok = true;
  return s;
}

// The nearest of `slices` elevations θ_k = k·90°/slices to wo's.
inline int nearest_elevation(const Vec3& wo, int slices) {
  const float theta = std::acos(std::clamp(wo.z, 0.0f, 1.0f));
  return std::min(int(theta / float(kPi / 2) * slices + 0.5f), slices - 1);
}

// The incident direction of table k of `slices`: elevation k·90°/slices, azimuth 0.
inline Vec3 table_incident(int k, int slices) {
  const double theta = k * (kPi / 2) / slices;
  return {float(std::sin(theta)), 0, float(std::cos(theta))};
}

// The turn about the normal that takes azimuth 0 onto wo's, as (cos, sin).
struct Turn {
  float c = 1, s = 0;
  explicit Turn(const Vec3& wo) {
    const float rho = std::sqrt(wo.x * wo.x + wo.y * wo.y);
    if (rho > 0) c = wo.x / rho, s = wo.y / rho;
  }
  Vec3 to_caller(const Vec3& v) const { return {c * v.x - s * v.y, s * v.x + c * v.y, v.z}; }
  Vec3 to_table(const Vec3& v) const { return {c * v.x + s * v.y, -s * v.x + c * v.y, v.z}; }
};

// The index i with cdf[i−1] ≤ u·cdf[n−1] < cdf[i] of a non-decreasing cdf[0, n) (cdf[−1] = 0),
// and u's remainder inside that step, in [0, 1).
inline int pick(const float* cdf, int n, float u, float* rest) {
  const float target = u * cdf[n - 1];
  const int i = int(std::min<std::ptrdiff_t>(std::upper_bound(cdf, cdf + n, target) - cdf, n - 1));
  const float lo = i > 0 ? cdf[i - 1] : 0.0f, width = cdf[i] - lo;
  *rest = width > 0 ? std::clamp((target - lo) / width, 0.0f, 0x1.fffffep-1f) : 0.5f;
  return i;
}

}  // namespace brdfbake::peers::detail
