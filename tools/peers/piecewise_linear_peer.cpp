// Peer 7b: the piecewise-linear 2D distribution of pbrt-v4's PiecewiseLinear2D (Dupuy & Jakob
// 2018): per elevation slice, g = 2 cos θ f on an (N+1) × (N+1) grid of vertices over the
// equal-area square [−1, 1]², interpolated bilinearly. Sampling is the marginal–conditional
// warp of that interpolant: a row strip by its mass, y inside it by inverting the strip's
// linear marginal, then x by inverting the conditional at y — whose cumulative sums are the
// linear blend of the two rows' — exactly, so the density is the interpolant over its total.
// A point off the disk is a failed sample (the interpolant is positive there only through the
// floor), so nothing is renormalised.
#include <cmath>
#include <vector>

#include "brdfbake/disk_map.h"
#include "peer_common.h"
#include "peer_sampler.h"

namespace brdfbake::peers {
namespace {

using namespace detail;

// The t in [0, 1) with ∫_0^t ((1 − s) a + s b) ds = u ∫_0^1 … (a, b ≥ 0, not both 0), in the
// form that stays exact as b → a.
float invert_linear(float a, float b, float u) {
  const float root = std::sqrt(std::max(0.0f, a * a + (b * b - a * a) * u));
  const float t = a + root > 0 ? u * (a + b) / (a + root) : u;
  return std::clamp(t, 0.0f, 0x1.fffffep-1f);
}

class PiecewiseLinear : public Peer {
 public:
  PiecewiseLinear(const Material& m, std::size_t bytes)
      : m_(m), slices_(std::max(1, m.theta_slices())),
        // Values and the rows' cumulative sums, ≈ 2 (N + 1)² floats a slice.
        n_(std::clamp(int(std::sqrt(double(bytes) / (8.0 * slices_))) - 1, 2, 1024)), v_(n_ + 1) {
    values_.resize(std::size_t(slices_) * v_ * v_);
    row_cdf_.resize(std::size_t(slices_) * v_ * n_);
    strip_cdf_.resize(std::size_t(slices_) * n_);
    for (int k = 0; k < slices_; ++k) build(k);
  }
  std::string name() const override { return "piecewise-linear " + std::to_string(n_) + "x" + std::to_string(n_); }
  std::size_t bytes() const override { return sizeof(float) * (values_.size() + row_cdf_.size() + strip_cdf_.size()); }

  PeerSample sample(const Vec3& wo, float, float u1, float u2) const override {
    const int k = nearest_elevation(wo, slices_);
    float rest;
    const int i = pick(&strip_cdf_[std::size_t(k) * n_], n_, u1, &rest);
    const float* lo = row_cdf(k, i), *hi = row_cdf(k, i + 1);
    const float t = invert_linear(lo[n_ - 1], hi[n_ - 1], rest);
    // The conditional at t: its cumulative sums blend the two rows' linearly.
    const float target = u2 * ((1 - t) * lo[n_ - 1] + t * hi[n_ - 1]);
    int a = 0, b = n_;  // the first j whose blended sum exceeds the target
    while (a < b) {
      const int mid = (a + b) / 2;
      if ((1 - t) * lo[mid] + t * hi[mid] > target) b = mid; else a = mid + 1;
    }
    const int j = std::min(a, n_ - 1);
    const float before = j > 0 ? (1 - t) * lo[j - 1] + t * hi[j - 1] : 0.0f;
    const float* va = value(k, i), *vb = value(k, i + 1);
    const float left = (1 - t) * va[j] + t * vb[j], right = (1 - t) * va[j + 1] + t * vb[j + 1];
    const float cell = 0.5f * (left + right);
    const float s = invert_linear(left, right, cell > 0 ? std::clamp((target - before) / (cell * step()), 0.0f, 0x1.fffffep-1f) : 0.5f);
    const float x = -1 + (j + s) * step(), y = -1 + (i + t) * step();
    if (!(x * x + y * y < 1)) return PeerSample{};
    const Dir local = disk_to_direction(DiskMap::equal_area, x, y);
    const Vec3 wi = Turn(wo).to_caller({float(local.x), float(local.y), float(local.z)});
    return finish(m_, wo, wi, pdf(wo, wi));
  }

  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    double x, y;
    direction_to_disk(DiskMap::equal_area, to_dir(Turn(wo).to_table(wi)), &x, &y);
    if (!(x * x + y * y < 1)) return 0.0f;
    const int k = nearest_elevation(wo, slices_);
    const float fx = float((x + 1) / step()), fy = float((y + 1) / step());
    const int j = std::clamp(int(fx), 0, n_ - 1), i = std::clamp(int(fy), 0, n_ - 1);
    const float s = fx - j, t = fy - i;
    const float* va = value(k, i), *vb = value(k, i + 1);
    const float f = (1 - t) * ((1 - s) * va[j] + s * va[j + 1]) + t * ((1 - s) * vb[j] + s * vb[j + 1]);
    const float total = strip_cdf_[std::size_t(k) * n_ + n_ - 1];
    return 0.5f * f / total;  // density over the square, dω = 2 dA
  }

 private:
  float step() const { return 2.0f / n_; }
  const float* value(int k, int row) const { return &values_[(std::size_t(k) * v_ + row) * v_]; }
  const float* row_cdf(int k, int row) const { return &row_cdf_[(std::size_t(k) * v_ + row) * n_]; }

  void build(int k) {
    const Vec3 wo = table_incident(k, slices_);
    float* values = &values_[std::size_t(k) * v_ * v_];
    double sum = 0;
    for (int row = 0; row < v_; ++row)
      for (int col = 0; col < v_; ++col) {
        const double x = -1 + col * double(step()), y = -1 + row * double(step());
        double g = 0;
        if (x * x + y * y < 1) {
          const Dir d = disk_to_direction(DiskMap::equal_area, x, y);
          g = 2 * d.z * luminance(m_.eval(wo, {float(d.x), float(d.y), float(d.z)}));
        }
        sum += values[row * v_ + col] = float(g);
      }
    // A floor of 1e-3 of the mean vertex keeps the density positive wherever f may be.
    const float floor = float(1e-3 * (sum > 0 ? sum : 1.0) / (double(v_) * v_));
    for (int i = 0; i < v_ * v_; ++i) values[i] += floor;
    float* strips = &strip_cdf_[std::size_t(k) * n_];
    for (int row = 0; row < v_; ++row) {
      float* cdf = &row_cdf_[(std::size_t(k) * v_ + row) * n_];
      float running = 0;
      for (int col = 0; col < n_; ++col) cdf[col] = running += 0.5f * (values[row * v_ + col] + values[row * v_ + col + 1]) * step();
    }
    float running = 0;
    for (int i = 0; i < n_; ++i) strips[i] = running += 0.5f * (row_cdf(k, i)[n_ - 1] + row_cdf(k, i + 1)[n_ - 1]) * step();
  }

  const Material& m_;
  int slices_, n_, v_;  // v_ = n_ + 1 vertices a side
  std::vector<float> values_, row_cdf_, strip_cdf_;  // K (N+1)², K (N+1) N, K N floats
};

}  // namespace

std::unique_ptr<Peer> piecewise_linear(const Material& material, std::size_t bytes) {
  return std::make_unique<PiecewiseLinear>(material, bytes);
}

}  // namespace brdfbake::peers
