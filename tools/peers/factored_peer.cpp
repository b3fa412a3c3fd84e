// Peer 5: Lawrence, Rusinkiewicz & Ramamoorthi 2004, a factored BRDF. The density of f·cos in
// the half vector, Y(θo; θh, φh) = f cos θi · 4 (wo·h) sin θh (wi the mirror of wo about h, φh
// from wo's azimuth), on 16 elevations θo (cell centres; the nearest serves wo) × a 32 × 16
// grid in (θh, φh) (2 × 2 points a cell), is factored by non-negative matrix factorisation
// (Lee & Seung's multiplicative updates): Y ≈ Σ_j u_j(θo) v_j(θh, φh), J terms; each v_j in
// turn ≈ Σ_k w_jk(θh) z_jk(φh), K terms. Sampling for wo picks a term (j, k) with probability
// ∝ u_j(θo) Σw_jk Σz_jk, then θh and φh from the 1D piecewise-constant CDFs of w_jk and z_jk
// (1e-3 of their mean added, so every bin keeps a density), and reflects wo about h; the pdf is
// that mixture over dθh dφh, over sin θh (to dω_h) and over 4 |wo·h| (to dω_i).
#include <cmath>
#include <vector>

#include "peer_common.h"
#include "peer_sampler.h"

namespace brdfbake::peers {
namespace {

using namespace detail;

constexpr int kElevations = 16, kThetaH = 32, kPhiH = 16, kIterations = 300;
constexpr double kThetaStep = (kPi / 2) / kThetaH, kPhiStep = 2 * kPi / kPhiH;

// Y (rows × cols, row-major) ≈ U (rows × terms) V (terms × cols), all non-negative: Lee & Seung
// 2001's multiplicative updates for the Frobenius norm, from a deterministic positive start.
void factorise(const std::vector<double>& y, int rows, int cols, int terms, std::vector<double>* u, std::vector<double>* v) {
  u->assign(std::size_t(rows) * terms, 0.0);
  v->assign(std::size_t(terms) * cols, 0.0);
  double mean = 0;
  for (double e : y) mean += e;
  mean = std::max(mean / double(y.size()), 1e-30);
  for (int r = 0; r < rows; ++r)
    for (int t = 0; t < terms; ++t) (*u)[std::size_t(r) * terms + t] = std::sqrt(mean) * (1 + 0.3 * std::sin(1.7 * r + 2.3 * t + 0.5));
  for (int t = 0; t < terms; ++t)
    for (int c = 0; c < cols; ++c) (*v)[std::size_t(t) * cols + c] = std::sqrt(mean) * (1 + 0.3 * std::cos(1.1 * c + 2.9 * t + 0.2));
  std::vector<double> num, den;
  for (int it = 0; it < kIterations; ++it) {
    // V ← V ⊙ (Uᵀ Y) / (Uᵀ U V)
    for (int t = 0; t < terms; ++t)
      for (int c = 0; c < cols; ++c) {
        double a = 0, b = 0;
        for (int r = 0; r < rows; ++r) {
          double uv = 0;
          for (int s = 0; s < terms; ++s) uv += (*u)[std::size_t(r) * terms + s] * (*v)[std::size_t(s) * cols + c];
          a += (*u)[std::size_t(r) * terms + t] * y[std::size_t(r) * cols + c];
          b += (*u)[std::size_t(r) * terms + t] * uv;
        }
        (*v)[std::size_t(t) * cols + c] *= b > 0 ? a / b : 0.0;
      }
    // U ← U ⊙ (Y Vᵀ) / (U V Vᵀ)
    for (int r = 0; r < rows; ++r)
      for (int t = 0; t < terms; ++t) {
        double a = 0, b = 0;
        for (int c = 0; c < cols; ++c) {
          double uv = 0;
          for (int s = 0; s < terms; ++s) uv += (*u)[std::size_t(r) * terms + s] * (*v)[std::size_t(s) * cols + c];
          a += y[std::size_t(r) * cols + c] * (*v)[std::size_t(t) * cols + c];
          b += uv * (*v)[std::size_t(t) * cols + c];
        }
        (*u)[std::size_t(r) * terms + t] *= b > 0 ? a / b : 0.0;
      }
  }
}

// Cumulative sums of w[0, n) after adding 1e-3 of their mean to each.
std::vector<float> floored_cdf(const double* w, int n, int stride) {
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += w[i * stride];
  const double floor = 1e-3 * std::max(mean / n, 1e-30);
  std::vector<float> cdf(n);
  double running = 0;
  for (int i = 0; i < n; ++i) cdf[i] = float(running += w[i * stride] + floor);
  return cdf;
}

class Factored : public Peer {
 public:
  Factored(const Material& m, int j_terms, int k_terms) : m_(m), j_(j_terms), k_(k_terms) {
    std::vector<double> y(std::size_t(kElevations) * kThetaH * kPhiH, 0.0);
    for (int r = 0; r < kElevations; ++r) fill_row(r, &y[std::size_t(r) * kThetaH * kPhiH]);
    std::vector<double> u, v;
    factorise(y, kElevations, kThetaH * kPhiH, j_, &u, &v);
    for (int j = 0; j < j_; ++j) {
      std::vector<double> w, z;
      factorise(std::vector<double>(v.begin() + std::ptrdiff_t(j) * kThetaH * kPhiH, v.begin() + std::ptrdiff_t(j + 1) * kThetaH * kPhiH),
                kThetaH, kPhiH, k_, &w, &z);
      for (int k = 0; k < k_; ++k) {
        theta_cdf_.push_back(floored_cdf(&w[std::size_t(k)], kThetaH, k_));
        phi_cdf_.push_back(floored_cdf(&z[std::size_t(k) * kPhiH], kPhiH, 1));
      }
    }
    // Each row's term weights: u_j(θo) times the floored factors' integrals.
    for (int r = 0; r < kElevations; ++r) {
      double running = 0;
      std::vector<float> cdf;
      for (int j = 0; j < j_; ++j)
        for (int k = 0; k < k_; ++k) {
          const std::size_t t = std::size_t(j) * k_ + k;
          cdf.push_back(float(running += std::max(u[std::size_t(r) * j_ + j], 0.0) * theta_cdf_[t].back() * phi_cdf_[t].back()));
        }
      if (!(running > 0)) std::fill(cdf.begin(), cdf.end(), 1.0f);  // no energy: any term
      term_cdf_.push_back(cdf);
    }
  }
  std::string name() const override { return "factored " + std::to_string(j_) + "x" + std::to_string(k_); }
  std::size_t bytes() const override { return sizeof(float) * (std::size_t(j_) * k_ * (kThetaH + kPhiH) + std::size_t(kElevations) * j_ * k_); }

  PeerSample sample(const Vec3& wo, float u0, float u1, float u2) const override {
    const std::vector<float>& terms = term_cdf_[row_of(wo)];
    float rest;
    const int t = pick(terms.data(), int(terms.size()), u0, &rest);
    float in_theta, in_phi;
    const int a = pick(theta_cdf_[t].data(), kThetaH, u1, &in_theta), b = pick(phi_cdf_[t].data(), kPhiH, u2, &in_phi);
    const float theta_h = float((a + in_theta) * kThetaStep), phi_h = float((b + in_phi) * kPhiStep);
    const Vec3 h = Turn(wo).to_caller({std::sin(theta_h) * std::cos(phi_h), std::sin(theta_h) * std::sin(phi_h), std::cos(theta_h)});
    if (!(dot3(wo, h) > 0)) return PeerSample{};
    const Vec3 wi = reflect(wo, h);
    return finish(m_, wo, wi, pdf(wo, wi));
  }

  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    const Vec3 h = unit(plus(wo, wi)), local = Turn(wo).to_table(h);
    // sin θh from the components, precise near the pole where the density's 1/sin θh is large.
    const float cos_h = dot3(wo, h), sin_t = std::sqrt(local.x * local.x + local.y * local.y);
    if (!(cos_h > 0) || !(sin_t > 0)) return 0.0f;
    const float theta_h = std::atan2(sin_t, local.z);
    float phi_h = std::atan2(local.y, local.x);
    if (phi_h < 0) phi_h += kTwoPiF;
    const int a = std::clamp(int(theta_h / float(kThetaStep)), 0, kThetaH - 1), b = std::clamp(int(phi_h / float(kPhiStep)), 0, kPhiH - 1);
    const std::vector<float>& terms = term_cdf_[row_of(wo)];
    double density = 0;  // over dθh dφh
    for (std::size_t t = 0; t < terms.size(); ++t) {
      const float p_term = (terms[t] - (t > 0 ? terms[t - 1] : 0.0f)) / terms.back();
      const std::vector<float>& ct = theta_cdf_[t], &cp = phi_cdf_[t];
      const float pa = (ct[a] - (a > 0 ? ct[a - 1] : 0.0f)) / ct.back(), pb = (cp[b] - (b > 0 ? cp[b - 1] : 0.0f)) / cp.back();
      density += double(p_term) * pa / kThetaStep * pb / kPhiStep;
    }
    return float(density / sin_t / (4 * cos_h));
  }

 private:
  static int row_of(const Vec3& wo) {
    const float theta = std::acos(std::clamp(wo.z, 0.0f, 1.0f));
    return std::min(int(theta / float(kPi / 2) * kElevations), kElevations - 1);
  }
  void fill_row(int r, double* row) const {
    const double theta_o = (r + 0.5) * (kPi / 2) / kElevations;
    const Vec3 wo{float(std::sin(theta_o)), 0, float(std::cos(theta_o))};
    for (int a = 0; a < kThetaH; ++a)
      for (int b = 0; b < kPhiH; ++b) {
        double sum = 0;
        for (int p = 0; p < 2; ++p)
          for (int q = 0; q < 2; ++q) {
            const double th = (a + 0.25 + 0.5 * p) * kThetaStep, ph = (b + 0.25 + 0.5 * q) * kPhiStep;
            const Vec3 h{float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th))};
            const float c = dot3(wo, h);
            const Vec3 wi = reflect(wo, h);
            if (c > 0 && wi.z > 0) sum += luminance(m_.eval(wo, wi)) * wi.z * 4 * c * std::sin(th);
          }
        row[a * kPhiH + b] = sum / 4;
      }
  }

  const Material& m_;
  int j_, k_;
  std::vector<std::vector<float>> theta_cdf_, phi_cdf_;  // a term (j, k): w_jk over θh, z_jk over φh
  std::vector<std::vector<float>> term_cdf_;             // an elevation: its terms' weights, cumulative
};

}  // namespace

std::unique_ptr<Peer> factored(const Material& material, int j_terms, int k_terms) {
  return std::make_unique<Factored>(material, j_terms, k_terms);
}

}  // namespace brdfbake::peers
