#include "peer_sampler.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "brdfbake/models.h"

namespace brdfbake::peers {
namespace {

constexpr float kPiF = float(kPi), kTwoPiF = float(2 * kPi), kInvPiF = float(kInvPi);

float dot3(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 scaled(const Vec3& a, float k) { return {a.x * k, a.y * k, a.z * k}; }
Vec3 plus(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 unit(const Vec3& a) { return scaled(a, 1 / std::sqrt(dot3(a, a))); }
// wo reflected about the unit vector h.
Vec3 reflect(const Vec3& wo, const Vec3& h) { return plus(scaled(h, 2 * dot3(wo, h)), scaled(wo, -1)); }

// The direction at polar angle (cos, sin) and azimuth φ about the unit axis n (Duff et al.
// 2017's branchless orthonormal basis).
Vec3 about(const Vec3& n, float cos_t, float sin_t, float phi) {
  const float sign = std::copysign(1.0f, n.z), a = -1 / (sign + n.z), b = n.x * n.y * a;
  const Vec3 t{1 + sign * n.x * n.x * a, sign * b, -sign * n.x}, s{b, sign + n.y * n.y * a, -n.y};
  return plus(plus(scaled(t, sin_t * std::cos(phi)), scaled(s, sin_t * std::sin(phi))), scaled(n, cos_t));
}

// A sample's weight from its density, with f from the material; not ok below the horizon or
// where the density vanishes.
PeerSample finish(const Material& m, const Vec3& wo, const Vec3& wi, float pdf) {
  PeerSample s;
  s.wi = wi;
  if (!(wi.z > 0) || !(pdf > 0)) return s;
  const Rgb f = m.eval(wo, wi);
  const float k = wi.z / pdf;
  s.pdf = pdf, s.weight = {f.r * k, f.g * k, f.b * k}, s.ok = true;
  return s;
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
    const float turn = kTwoPiF * u2;
    const float phi = std::atan2(ay_ * std::sin(turn), ax_ * std::cos(turn));  // keeps u2's quadrant
    const float cp = std::cos(phi), sp = std::sin(phi);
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
  material.brdf().visit([&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    if constexpr (std::is_same_v<C, models::Channels<models::Phong>> || std::is_same_v<C, models::Channels<models::Blinn>>) {
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.kd; }),
                                     channel_luminance(c, [](const auto& m) { return m.ks; }));
      const float n = float(c.channel[0].n);  // the exponent of the first channel
      if constexpr (std::is_same_v<C, models::Channels<models::Phong>>) {
        out.push_back(std::make_unique<PhongLobe>(material, share, n));
      } else {
        out.push_back(std::make_unique<BlinnLobe>(material, share, n));
      }
    } else if constexpr (std::is_same_v<C, models::Channels<models::Ward>>) {
      const float share = lobe_share(channel_luminance(c, [](const auto& m) { return m.rho_d; }),
                                     channel_luminance(c, [](const auto& m) { return m.rho_s; }));
      out.push_back(std::make_unique<WardLobe>(material, share, float(c.channel[0].alpha_x), float(c.channel[0].alpha_y)));
    }
  });
  return out;
}

}  // namespace brdfbake::peers
