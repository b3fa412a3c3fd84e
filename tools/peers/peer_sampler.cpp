#include "peer_sampler.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "brdfbake/disk_map.h"
#include "brdfbake/models.h"
#include "brdfbake/models/gauss_legendre.h"
#include "peer_common.h"

namespace brdfbake::peers {
namespace {

using namespace detail;

// The direction at polar angle (cos, sin) and azimuth φ about the unit axis n (Duff et al.
// 2017's branchless orthonormal basis).
Vec3 about(const Vec3& n, float cos_t, float sin_t, float phi) {
  const float sign = std::copysign(1.0f, n.z), a = -1 / (sign + n.z), b = n.x * n.y * a;
  const Vec3 t{1 + sign * n.x * n.x * a, sign * b, -sign * n.x}, s{b, sign + n.y * n.y * a, -n.y};
  return plus(plus(scaled(t, sin_t * std::cos(phi)), scaled(s, sin_t * std::sin(phi))), scaled(n, cos_t));
}

// The azimuth φ with tan φ = (a / b) tan 2πu, in 2πu's quadrant (u uniform in [0, 1)): the
// elliptical azimuths of Ward's and Ashikhmin–Shirley's anisotropic lobes, as (cos φ, sin φ).
void elliptic_azimuth(float u, float a, float b, float* cos_phi, float* sin_phi) {
  const float turn = kTwoPiF * u, phi = std::atan2(a * std::sin(turn), b * std::cos(turn));
  *cos_phi = std::cos(phi), *sin_phi = std::sin(phi);
}

class Uniform : public Peer {
 public:
  explicit Uniform(const Material& m) : m_(m) {}
  std::string name() const override { return "uniform"; }
  PeerSample sample(const Vec3& wo, float, float u1, float u2) const override {
    const float z = u1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = kTwoPiF * u2;
    return finish(m_, wo, {r * std::cos(phi), r * std::sin(phi), z}, 1 / kTwoPiF);
  }
  float pdf(const Vec3&, const Vec3& wi) const override { return wi.z > 0 ? 1 / kTwoPiF : 0.0f; }

 private:
  const Material& m_;
};

class Cosine : public Peer {
 public:
  explicit Cosine(const Material& m) : m_(m) {}
  std::string name() const override { return "cosine"; }
  PeerSample sample(const Vec3& wo, float, float u1, float u2) const override {
    const Vec3 wi = cosine_hemisphere(u1, u2);
    return finish(m_, wo, wi, wi.z * kInvPiF);
  }
  float pdf(const Vec3&, const Vec3& wi) const override { return wi.z > 0 ? wi.z * kInvPiF : 0.0f; }

 private:
  const Material& m_;
};

// A specular lobe's direction and density, mixed with cosine sampling of the diffuse term:
// the lobe with probability `lobe_share`.
class LobeAndCosine : public Peer {
 public:
  LobeAndCosine(const Material& m, float lobe_share) : m_(m), share_(lobe_share) {}
  PeerSample sample(const Vec3& wo, float u0, float u1, float u2) const override {
    const Vec3 wi = u0 < share_ ? lobe_direction(wo, u1, u2) : cosine_hemisphere(u1, u2);
    return finish(m_, wo, wi, pdf(wo, wi));
  }
  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    return share_ * lobe_pdf(wo, wi) + (1 - share_) * wi.z * kInvPiF;
  }

 protected:
  virtual Vec3 lobe_direction(const Vec3& wo, float u1, float u2) const = 0;
  virtual float lobe_pdf(const Vec3& wo, const Vec3& wi) const = 0;

 private:
  const Material& m_;
  float share_;
};

// cos^n α about the mirror direction r: cos α = u^(1/(n+1)), density (n+1)/(2π) cos^n α.
class PhongLobe : public LobeAndCosine {
 public:
  PhongLobe(const Material& m, float share, float n) : LobeAndCosine(m, share), n_(n) {}
  std::string name() const override { return "phong lobe"; }

 protected:
  Vec3 lobe_direction(const Vec3& wo, float u1, float u2) const override {
    const float c = std::pow(u1, 1 / (n_ + 1)), s = std::sqrt(std::max(0.0f, 1 - c * c));
    return about({-wo.x, -wo.y, wo.z}, c, s, kTwoPiF * u2);
  }
  float lobe_pdf(const Vec3& wo, const Vec3& wi) const override {
    const float c = dot3({-wo.x, -wo.y, wo.z}, wi);
    return c > 0 ? (n_ + 1) / kTwoPiF * std::pow(c, n_) : 0.0f;
  }

 private:
  float n_;
};

// A half-vector lobe: h drawn about the normal, wi = wo reflected about h, density
// p_h(h) / (4 wo·h).
class HalfVectorLobe : public LobeAndCosine {
 public:
  using LobeAndCosine::LobeAndCosine;

 protected:
  virtual Vec3 half_vector(float u1, float u2) const = 0;
  virtual float half_vector_pdf(const Vec3& h) const = 0;
  Vec3 lobe_direction(const Vec3& wo, float u1, float u2) const override { return reflect(wo, half_vector(u1, u2)); }
  float lobe_pdf(const Vec3& wo, const Vec3& wi) const override {
    const Vec3 h = unit(plus(wo, wi));
    const float oh = dot3(wo, h);
    return oh > 0 && h.z > 0 ? half_vector_pdf(h) / (4 * oh) : 0.0f;
  }
};

// Blinn: cos θh = u^(1/(n+1)), p_h = (n+1)/(2π) cos^n θh.
class BlinnLobe : public HalfVectorLobe {
 public:
  BlinnLobe(const Material& m, float share, float n) : HalfVectorLobe(m, share), n_(n) {}
  std::string name() const override { return "blinn lobe"; }

 protected:
  Vec3 half_vector(float u1, float u2) const override {
    const float c = std::pow(u1, 1 / (n_ + 1)), s = std::sqrt(std::max(0.0f, 1 - c * c)), phi = kTwoPiF * u2;
    return {s * std::cos(phi), s * std::sin(phi), c};
  }
  float half_vector_pdf(const Vec3& h) const override { return (n_ + 1) / kTwoPiF * std::pow(h.z, n_); }

 private:
  float n_;
};

// Ward (Walter 2005): φh = atan(αy/αx · tan 2πu2) in u2's quadrant, tan²θh = −log u1 /
// (cos²φh/αx² + sin²φh/αy²); p_h = exp(−tan²θh (cos²φh/αx² + sin²φh/αy²)) / (π αx αy cos³θh).
class WardLobe : public HalfVectorLobe {
 public:
  WardLobe(const Material& m, float share, float ax, float ay) : HalfVectorLobe(m, share), ax_(ax), ay_(ay) {}
  std::string name() const override { return "ward lobe"; }

 protected:
  Vec3 half_vector(float u1, float u2) const override {
    float cp, sp;
    elliptic_azimuth(u2, ay_, ax_, &cp, &sp);
    const float tan2 = -std::log(std::max(1 - u1, 1e-30f)) / (cp * cp / (ax_ * ax_) + sp * sp / (ay_ * ay_));
    const float c = 1 / std::sqrt(1 + tan2), s = std::sqrt(tan2) * c;
    return {s * cp, s * sp, c};
  }
  float half_vector_pdf(const Vec3& h) const override {
    const float c = h.z, e = (h.x * h.x / (ax_ * ax_) + h.y * h.y / (ay_ * ay_)) / (c * c);
    return std::exp(-e) / (kPiF * ax_ * ay_ * c * c * c);
  }

 private:
  float ax_, ay_;
};

// Ashikhmin–Shirley (2000, §4): φh = atan(sqrt((nu+1)/(nv+1)) tan ψ) in ψ = 2πu2's quadrant,
// cos θh = u1^(1/(nu cos²φh + nv sin²φh + 1)); p_h = sqrt((nu+1)(nv+1))/(2π) cos θh^e with
// e = nu cos²φh + nv sin²φh.
class AshikhminShirleyLobe : public HalfVectorLobe {
 public:
  AshikhminShirleyLobe(const Material& m, float share, float nu, float nv) : HalfVectorLobe(m, share), nu_(nu), nv_(nv) {}
  std::string name() const override { return "ashikhmin-shirley lobe"; }

 protected:
  Vec3 half_vector(float u1, float u2) const override {
    float cp, sp;
    elliptic_azimuth(u2, std::sqrt(nu_ + 1), std::sqrt(nv_ + 1), &cp, &sp);
    const float c = std::pow(1 - u1, 1 / (nu_ * cp * cp + nv_ * sp * sp + 1)), s = std::sqrt(std::max(0.0f, 1 - c * c));
    return {s * cp, s * sp, c};
  }
  float half_vector_pdf(const Vec3& h) const override {
    const float sin2 = h.x * h.x + h.y * h.y;
    const float e = sin2 > 0 ? (nu_ * h.x * h.x + nv_ * h.y * h.y) / sin2 : nu_;
    return std::sqrt((nu_ + 1) * (nv_ + 1)) / kTwoPiF * std::pow(h.z, e);
  }

 private:
  float nu_, nv_;
};

// Giles (2010)'s single-precision inverse error function, as pbrt-v3 takes it.
float erf_inverse(float x) {
  x = std::clamp(x, -0.99999f, 0.99999f);
  float w = -std::log((1 - x) * (1 + x)), p;
  if (w < 5) {
    w = w - 2.5f;
    p = 2.81022636e-08f;
    p = 3.43273939e-07f + p * w;
    p = -3.5233877e-06f + p * w;
    p = -4.39150654e-06f + p * w;
    p = 0.00021858087f + p * w;
    p = -0.00125372503f + p * w;
    p = -0.00417768164f + p * w;
    p = 0.246640727f + p * w;
    p = 1.50140941f + p * w;
  } else {
    w = std::sqrt(w) - 3;
    p = -0.000200214257f;
    p = 0.000100950558f + p * w;
    p = 0.00134934322f + p * w;
    p = -0.00367342844f + p * w;
    p = 0.00573950773f + p * w;
    p = -0.0076224613f + p * w;
    p = 0.00943887047f + p * w;
    p = 1.00167406f + p * w;
    p = 2.83297682f + p * w;
  }
  return p * x;
}

// Cook–Torrance's Beckmann lobe by its visible normals (Heitz & d'Eon 2014), as pbrt-v3 draws
// them: wo stretched to unit roughness, a slope drawn from the distribution of visible slopes
// there (x by a safeguarded Newton inversion of its CDF, y by erf⁻¹), turned and unstretched.
// p_h = D(h) G1(wo) max(0, wo·h) / cos θo with Smith's exact Beckmann G1 = 1 / (1 + Λ),
// Λ(a) = (erf a − 1)/2 + exp(−a²) / (2 a √π), a = 1 / (m tan θo).
class BeckmannVisibleLobe : public LobeAndCosine {
 public:
  BeckmannVisibleLobe(const Material& mat, float share, float m) : LobeAndCosine(mat, share), m_(m) {}
  std::string name() const override { return "beckmann visible normals"; }

 protected:
  Vec3 lobe_direction(const Vec3& wo, float u1, float u2) const override {
    const Vec3 w = unit({m_ * wo.x, m_ * wo.y, wo.z});
    float sx, sy;
    unit_slope(w.z, u1, u2, &sx, &sy);
    const float rho = std::sqrt(w.x * w.x + w.y * w.y);
    const float cp = rho > 0 ? w.x / rho : 1.0f, sp = rho > 0 ? w.y / rho : 0.0f;
    const float tx = cp * sx - sp * sy, ty = sp * sx + cp * sy;
    return reflect(wo, unit({-m_ * tx, -m_ * ty, 1}));
  }
  float lobe_pdf(const Vec3& wo, const Vec3& wi) const override {
    const Vec3 h = unit(plus(wo, wi));
    const float oh = dot3(wo, h);
    if (!(oh > 0) || !(h.z > 0)) return 0.0f;
    const float c2 = h.z * h.z, d = std::exp((c2 - 1) / (m_ * m_ * c2)) / (kPiF * m_ * m_ * c2 * c2);
    return d * g1(wo) * oh / wo.z / (4 * oh);
  }

 private:
  float g1(const Vec3& wo) const {
    const float sin_o = std::sqrt(std::max(0.0f, 1 - wo.z * wo.z));
    if (!(sin_o > 0)) return 1.0f;
    const float a = wo.z / (m_ * sin_o);
    const float lambda = 0.5f * (std::erf(a) - 1) + std::exp(-a * a) / (2 * a * std::sqrt(kPiF));
    return 1 / (1 + lambda);
  }
  // A slope of the unit-roughness Beckmann surface seen from elevation cos θ (pbrt-v3's
  // BeckmannSample11).
  static void unit_slope(float cos_t, float u1, float u2, float* sx, float* sy) {
    if (cos_t > 0.9999f) {
      const float r = std::sqrt(-std::log(1 - u1)), phi = kTwoPiF * u2;
      *sx = r * std::cos(phi), *sy = r * std::sin(phi);
      return;
    }
    const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t)), tan_t = sin_t / cos_t, cot_t = 1 / tan_t;
    const float inv_sqrt_pi = 1 / std::sqrt(kPiF), theta = std::acos(cos_t);
    float a = -1, c = std::erf(cot_t);
    const float x = std::max(u1, 1e-6f);
    const float fit = 1 + theta * (-0.876f + theta * (0.4265f - 0.0594f * theta));
    float b = c - (1 + c) * std::pow(1 - x, fit);
    const float normalization = 1 / (1 + c + inv_sqrt_pi * tan_t * std::exp(-cot_t * cot_t));
    for (int it = 1; it < 10; ++it) {
      if (!(b >= a && b <= c)) b = 0.5f * (a + c);
      const float inv = erf_inverse(b);
      const float value = normalization * (1 + b + inv_sqrt_pi * tan_t * std::exp(-inv * inv)) - x;
      if (std::fabs(value) < 1e-5f) break;
      if (value > 0) c = b; else a = b;
      b -= value / (normalization * (1 - inv * tan_t));
    }
    *sx = erf_inverse(b);
    *sy = erf_inverse(2 * std::max(u2, 1e-6f) - 1);
  }

  float m_;
};

// The paper's cosine lobes (Montes et al. 2008 §4.1), with the exponent fitted instead of by
// hand: a lobe cos^n α about the mirror direction r of wo, whose mean cos α is (n+1)/(n+2), takes
// the n at which that mean is f·cos's, n = (2m − 1)/(1 − m) with m = ∫ f cos (r·wi)₊ dω /
// ∫ f cos dω (clamped to [0, 10⁴]); m by a 64 × 128 midpoint rule in (cos θi, φi), at 32
// elevations θ_k = (k + ½)·90°/32 of wo (azimuth 0), the nearest serving each wo.
//   S²: the lobe over the whole sphere, a direction below the horizon a failed sample.
//   Ω:  the lobe restricted to the hemisphere, drawn again until above it; its density is the
//       lobe's over P(above), tabulated per fitted elevation on 256 elevations of r and
//       interpolated linearly (P from a 1D rule over α; see above_share).
class FittedCosineLobe : public Peer {
 public:
  static constexpr int kAngles = 32, kShareTable = 256;
  FittedCosineLobe(const Material& m, bool hemisphere) : m_(m), hemisphere_(hemisphere) {
    for (int k = 0; k < kAngles; ++k) {
      const double theta = (k + 0.5) * (kPi / 2) / kAngles;
      exponent_[k] = fit(m, theta);
      if (hemisphere_)
        for (int j = 0; j < kShareTable; ++j) share_[k][j] = above_share(exponent_[k], j * (kPi / 2) / (kShareTable - 1));
    }
  }
  std::string name() const override { return hemisphere_ ? "cosine lobe (hemisphere)" : "cosine lobe (sphere)"; }
  PeerSample sample(const Vec3& wo, float, float u1, float u2) const override {
    const float n = exponent_[angle_of(wo)];
    const Vec3 r{-wo.x, -wo.y, wo.z};
    std::uint32_t state = 0x9e3779b9u ^ std::uint32_t(u1 * 4294967296.0f) ^ (std::uint32_t(u2 * 4294967296.0f) * 0x85ebca6bu);
    for (int tries = 0; tries < 64; ++tries) {
      const float c = std::pow(u1, 1 / (n + 1)), s = std::sqrt(std::max(0.0f, 1 - c * c));
      const Vec3 wi = about(r, c, s, kTwoPiF * u2);
      if (wi.z > 0 || !hemisphere_) return finish(m_, wo, wi, pdf(wo, wi));
      state = state * 747796405u + 2891336453u, u1 = float(state >> 8) * 0x1p-24f;  // drawn again
      state = state * 747796405u + 2891336453u, u2 = float(state >> 8) * 0x1p-24f;
    }
    return PeerSample{};
  }
  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    const int k = angle_of(wo);
    const float n = exponent_[k], c = dot3({-wo.x, -wo.y, wo.z}, wi);
    if (!(c > 0)) return 0.0f;
    const float lobe = (n + 1) / kTwoPiF * std::pow(c, n);
    if (!hemisphere_) return lobe;
    const float t = std::acos(std::clamp(wo.z, 0.0f, 1.0f)) / float(kPi / 2) * (kShareTable - 1);
    const int j = std::min(int(t), kShareTable - 2);
    return lobe / (share_[k][j] + (t - j) * (share_[k][j + 1] - share_[k][j]));
  }

 private:
  static int angle_of(const Vec3& wo) {
    const float theta = std::acos(std::clamp(wo.z, 0.0f, 1.0f));
    return std::min(int(theta / float(kPi / 2) * kAngles), kAngles - 1);
  }
  static float fit(const Material& m, double theta) {
    const Vec3 wo{float(std::sin(theta)), 0, float(std::cos(theta))}, r{-wo.x, 0, wo.z};
    double all = 0, moment = 0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 128; ++j) {
        const float z = (i + 0.5f) / 64, rho = std::sqrt(1 - z * z), phi = (j + 0.5f) * kTwoPiF / 128;
        const Vec3 wi{rho * std::cos(phi), rho * std::sin(phi), z};
        const double g = luminance(m.eval(wo, wi)) * z;  // f cos θ; dω = dz dφ
        all += g, moment += g * std::max(0.0f, dot3(r, wi));
      }
    const double mean = all > 0 ? moment / all : 0.5;
    return float(std::clamp((2 * mean - 1) / std::max(1 - mean, 1e-6), 0.0, 1e4));
  }
  // P(a direction of the lobe cos^n α about r at elevation θr lies above the horizon):
  // ∫ (n+1) cos^n α sin α · share(α) dα over α ∈ [0, π/2], where the circle at α about r is
  // above the horizon for the share acos(−cot α cot θr)/π of its azimuths (all of it while
  // α ≤ π/2 − θr). 4-point Gauss–Legendre on 16 panels either side of that knee.
  static float above_share(float n, double theta_r) {
    const double knee = kPi / 2 - theta_r;
    auto integrand = [&](double a) {
      double share = 1;
      if (a > knee) share = std::acos(std::clamp(-std::cos(theta_r) * std::cos(a) / (std::sin(theta_r) * std::sin(a)), -1.0, 1.0)) / kPi;
      return (n + 1) * std::pow(std::cos(a), n) * std::sin(a) * share;
    };
    double total = 0;
    for (const auto& [lo, hi] : {std::pair{0.0, knee}, {knee, kPi / 2}}) {
      if (!(hi > lo)) continue;
      for (int p = 0; p < 16; ++p)
        for (int k = 0; k < 4; ++k) {
          const double a = lo + (hi - lo) * (p + 0.5 * (1 + models::kGauss4Nodes[k])) / 16;
          total += 0.5 * models::kGauss4Weights[k] * (hi - lo) / 16 * integrand(a);
        }
    }
    return float(std::clamp(total, 1e-6, 1.0));
  }

  const Material& m_;
  bool hemisphere_;
  float exponent_[kAngles];
  float share_[kAngles][kShareTable];
};

// The paper's uniform CDF (§4.3), as a table: per elevation slice (as many as the baked
// material's, θ_k = k·90°/K, the nearest serving each wo, turned onto its azimuth), an N × N
// grid over the equal-area disk, each cell weighted by the mean of g = 2 cos θ f at its 4 × 4
// points (plus 1e-3 of the slice's mean cell, so no cell where f may be positive is left
// out), a marginal CDF over rows and one over each row's cells. A cell is picked by the two
// CDFs and a point drawn uniformly in it, again while it falls off the disk: the density is the
// cell's pick probability (read off the CDFs) over its area and the disk's share of the draws.
// N is chosen so that the K (N² + N + 1) floats take `bytes`. Isotropic materials only (it
// ignores wo's azimuth but for the turn).
class TabulatedCdf : public Peer {
 public:
  TabulatedCdf(const Material& m, std::size_t bytes)
      : m_(m), slices_(std::max(1, m.theta_slices())),
        n_(std::clamp(int(std::sqrt(double(bytes) / (4.0 * slices_))), 2, 1024)) {  // ≈ sqrt(bytes / 4K)
    rows_.resize(std::size_t(slices_) * n_);
    cells_.resize(std::size_t(slices_) * n_ * n_);
    in_disk_.resize(std::size_t(slices_));
    for (int k = 0; k < slices_; ++k) build(k);
  }
  std::string name() const override { return "tabulated cdf " + std::to_string(n_) + "x" + std::to_string(n_); }
  std::size_t bytes() const override { return sizeof(float) * (rows_.size() + cells_.size() + in_disk_.size()); }
  PeerSample sample(const Vec3& wo, float u0, float u1, float u2) const override {
    const int k = slice_of(wo);
    const float* rows = &rows_[std::size_t(k) * n_];
    const float* cells = &cells_[std::size_t(k) * n_ * n_];
    std::uint32_t state = 0x2545f491u ^ std::uint32_t(u0 * 4294967296.0f);
    for (int tries = 0; tries < 64; ++tries) {
      const int row = int(std::min<std::ptrdiff_t>(std::upper_bound(rows, rows + n_, u0 * rows[n_ - 1]) - rows, n_ - 1));
      const float* in_row = cells + std::size_t(row) * n_;
      const int col = int(std::min<std::ptrdiff_t>(std::upper_bound(in_row, in_row + n_, u1 * in_row[n_ - 1]) - in_row, n_ - 1));
      const float x = -1 + (col + u2) * 2.0f / n_, y = -1 + (row + next(&state)) * 2.0f / n_;
      if (x * x + y * y < 1) {
        const Dir local = disk_to_direction(DiskMap::equal_area, x, y);
        const Vec3 wi = Turn(wo).to_caller({float(local.x), float(local.y), float(local.z)});
        return finish(m_, wo, wi, pdf(wo, wi));
      }
      u0 = next(&state), u1 = next(&state), u2 = next(&state);
    }
    return PeerSample{};
  }
  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    const Vec3 turned = Turn(wo).to_table(wi);
    const Dir local = to_dir(turned);
    double x, y;
    direction_to_disk(DiskMap::equal_area, local, &x, &y);
    const int col = std::clamp(int((x + 1) * 0.5 * n_), 0, n_ - 1), row = std::clamp(int((y + 1) * 0.5 * n_), 0, n_ - 1);
    if (!(x * x + y * y < 1)) return 0.0f;
    const int k = slice_of(wo);
    const float* rows = &rows_[std::size_t(k) * n_];
    const float* in_row = &cells_[(std::size_t(k) * n_ + row) * n_];
    // The pick's probabilities, read off the CDFs as the draw uses them.
    const float p_row = (rows[row] - (row > 0 ? rows[row - 1] : 0.0f)) / rows[n_ - 1];
    const float p_col = in_row[n_ - 1] > 0 ? (in_row[col] - (col > 0 ? in_row[col - 1] : 0.0f)) / in_row[n_ - 1] : 0.0f;
    const float side = 2.0f / n_;
    return 0.5f * p_row * p_col / (side * side * in_disk_[k]);  // dω = 2 dA
  }

 private:
  static float next(std::uint32_t* state) {
    *state = *state * 747796405u + 2891336453u;
    return float(*state >> 8) * 0x1p-24f;
  }
  int slice_of(const Vec3& wo) const { return nearest_elevation(wo, slices_); }
  void build(int k) {
    const double side = 2.0 / n_;
    const Vec3 wo = table_incident(k, slices_);
    std::vector<double> weight(std::size_t(n_) * n_, 0.0);
    double total = 0;
    for (int row = 0; row < n_; ++row)
      for (int col = 0; col < n_; ++col) {
        double sum = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double x = -1 + (col + (b + 0.5) / 4) * side, y = -1 + (row + (a + 0.5) / 4) * side;
            if (x * x + y * y >= 1) continue;
            const Dir d = disk_to_direction(DiskMap::equal_area, x, y);
            sum += 2 * d.z * luminance(m_.eval(wo, {float(d.x), float(d.y), float(d.z)}));
          }
        total += weight[std::size_t(row) * n_ + col] = sum / 16;
      }
    const double floor = 1e-3 * (total > 0 ? total : 1.0) / (double(n_) * n_);
    double in_disk = 0, all = 0;
    for (int row = 0; row < n_; ++row)
      for (int col = 0; col < n_; ++col) {
        const double x0 = -1 + col * side, y0 = -1 + row * side;
        const double share = rect_disk_share(x0, y0, x0 + side, y0 + side);
        double& w = weight[std::size_t(row) * n_ + col];
        w = share > 0 ? w + floor : 0.0;
        all += w, in_disk += w * share;
      }
    float* rows = &rows_[std::size_t(k) * n_];
    float* cells = &cells_[std::size_t(k) * n_ * n_];
    double running_rows = 0;
    for (int row = 0; row < n_; ++row) {
      double running = 0;
      for (int col = 0; col < n_; ++col) cells[std::size_t(row) * n_ + col] = float(running += weight[std::size_t(row) * n_ + col]);
      rows[row] = float(running_rows += running);
    }
    in_disk_[k] = float(all > 0 ? in_disk / all : 1.0);  // the share of draws landing in the disk
  }

  const Material& m_;
  int slices_, n_;
  std::vector<float> rows_, cells_, in_disk_;  // K·N, K·N², K floats
};

// The lobes' weights of a material with diffuse and specular coefficients per channel.
float lobe_share(double diffuse, double specular) {
  return diffuse + specular > 0 ? float(specular / (diffuse + specular)) : 1.0f;
}
template <class C, class Get>
double channel_luminance(const C& c, Get&& get) {
  if (c.count == 1) return get(c.channel[0]);
  return luminance(get(c.channel[0]), get(c.channel[1]), get(c.channel[2]));
}

}  // namespace

std::unique_ptr<Peer> tabulated_cdf(const Material& material, std::size_t bytes) {
  return std::make_unique<TabulatedCdf>(material, bytes);
}

Vec3 cosine_hemisphere(float u0, float u1) {
  const float ox = 2 * u0 - 1, oy = 2 * u1 - 1;
  if (ox == 0 && oy == 0) return {0, 0, 1};
  constexpr float kQuarter = float(kPi / 4), kHalf = float(kPi / 2);
  float r, theta;
  if (std::fabs(ox) > std::fabs(oy)) {
    r = ox, theta = kQuarter * (oy / ox);
  } else {
    r = oy, theta = kHalf - kQuarter * (ox / oy);
  }
  const float x = r * std::cos(theta), y = r * std::sin(theta);
  return {x, y, std::sqrt(std::max(0.0f, 1 - x * x - y * y))};
}

std::vector<std::unique_ptr<Peer>> peers_for(const Material& material) {
  std::vector<std::unique_ptr<Peer>> out;
  out.push_back(std::make_unique<Uniform>(material));
  out.push_back(std::make_unique<Cosine>(material));
  out.push_back(std::make_unique<FittedCosineLobe>(material, false));
  out.push_back(std::make_unique<FittedCosineLobe>(material, true));
  material.brdf().visit([&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    if constexpr (std::is_same_v<C, models::Channels<models::Phong>> || std::is_same_v<C, models::Channels<models::Blinn>>) {
      // Blinn's lobe is normalised (albedo ≈ ks); Phong's cos^n is not: 2π ks / (n + 2) at the normal.
      constexpr bool kPhong = std::is_same_v<C, models::Channels<models::Phong>>;
      const float n = float(c.channel[0].n);  // the exponent of the first channel
      const double ks = channel_luminance(c, [](const auto& m) { return m.ks; }) * (kPhong ? 2 * kPi / (n + 2) : 1.0);
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.kd; }), ks);
      if constexpr (kPhong) {
        out.push_back(std::make_unique<PhongLobe>(material, share, n));
      } else {
        out.push_back(std::make_unique<BlinnLobe>(material, share, n));
      }
    } else if constexpr (std::is_same_v<C, models::Channels<models::CookTorrance>>) {
      // The lobe's albedo at the normal: ks times Fresnel there.
      const double specular = channel_luminance(c, [](const auto& m) {
        const double f0 = m.use_f0 ? m.f0 : std::pow((m.eta - 1) / (m.eta + 1), 2);
        return m.ks * f0;
      });
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.kd; }), specular);
      out.push_back(std::make_unique<BeckmannVisibleLobe>(material, share, float(c.channel[0].m)));
    } else if constexpr (std::is_same_v<C, models::Channels<models::AshikhminShirley>>) {
      // The lobe's albedo at the normal ≈ rs, the diffuse term's ≈ rd (1 − rs).
      const double rs = channel_luminance(c, [](const auto& m) { return m.rs; });
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.rd * (1 - m.rs); }), rs);
      out.push_back(std::make_unique<AshikhminShirleyLobe>(material, share, float(c.channel[0].nu), float(c.channel[0].nv)));
    } else if constexpr (std::is_same_v<C, models::Channels<models::Ward>>) {
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.rho_d; }),
                                     channel_luminance(c, [](const auto& m) { return m.rho_s; }));
      out.push_back(std::make_unique<WardLobe>(material, share, float(c.channel[0].alpha_x), float(c.channel[0].alpha_y)));
    }
  });
  return out;
}

}  // namespace brdfbake::peers
