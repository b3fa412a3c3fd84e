// Peer 6: Lawrence, Rusinkiewicz & Ramamoorthi 2005, adaptive numerical CDFs. Per elevation
// slice, f·cos over (s, φ) = (1 − cos θi, azimuth), where dω = ds dφ, on a 128 × 128 grid (the
// mean of 2 × 2 points a cell, plus 1e-3 of the mean cell so that no cell where f may be
// positive is left out); the cascade is a marginal CDF over s and, for each of the 128 rows
// of s, a conditional CDF over φ. Each CDF is a polyline through the grid's cumulative sums,
// compressed by Douglas–Peucker: vertices are dropped while the CDF moves by at most 1/500 of
// its total. Sampling inverts the compressed polylines, so the density is their slope — the
// marginal's at s times the conditional's at φ of the row s falls in — exactly what pdf()
// reads back.
#include <cmath>
#include <vector>

#include "peer_common.h"
#include "peer_sampler.h"

namespace brdfbake::peers {
namespace {

using namespace detail;

constexpr int kRows = 128, kColumns = 128;
constexpr double kTolerance = 1.0 / 500;

// A compressed CDF: vertices (x, F) with x and F increasing, F from 0 to its total.
struct Polyline {
  std::vector<float> x, f;

  // x at which the polyline reaches u · total (u in [0, 1)).
  float invert(float u) const {
    const float target = u * f.back();
    const std::size_t i = std::clamp<std::size_t>(std::size_t(std::upper_bound(f.begin(), f.end(), target) - f.begin()), 1, f.size() - 1);
    const float rise = f[i] - f[i - 1];
    const float t = rise > 0 ? std::clamp((target - f[i - 1]) / rise, 0.0f, 1.0f) : 0.5f;
    return std::min(x[i - 1] + t * (x[i] - x[i - 1]), std::nextafter(x.back(), x.front()));
  }
  // The density at x: the slope of the segment holding x over the total.
  float density(float at) const {
    const std::size_t i = std::clamp<std::size_t>(std::size_t(std::upper_bound(x.begin(), x.end(), at) - x.begin()), 1, x.size() - 1);
    return (f[i] - f[i - 1]) / ((x[i] - x[i - 1]) * f.back());
  }
};

// Douglas–Peucker on the cumulative sums cdf[0..n] at x = lo + i·step: keeps the ends and, in
// turn, the vertex farthest (vertically) from the chord while that distance exceeds `tol`.
void simplify(const std::vector<double>& cdf, int a, int b, double tol, std::vector<bool>* keep) {
  int worst = -1;
  double far = tol;
  for (int i = a + 1; i < b; ++i) {
    const double chord = cdf[a] + (cdf[b] - cdf[a]) * (i - a) / double(b - a);
    if (std::fabs(cdf[i] - chord) > far) far = std::fabs(cdf[i] - chord), worst = i;
  }
  if (worst < 0) return;
  (*keep)[worst] = true;
  simplify(cdf, a, worst, tol, keep);
  simplify(cdf, worst, b, tol, keep);
}

Polyline compress(const std::vector<double>& weights, float lo, float hi) {
  const int n = int(weights.size());
  std::vector<double> cdf(n + 1, 0.0);
  for (int i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + weights[i];
  std::vector<bool> keep(n + 1, false);
  keep[0] = keep[n] = true;
  simplify(cdf, 0, n, kTolerance * cdf[n], &keep);
  Polyline p;
  for (int i = 0; i <= n; ++i)
    if (keep[i]) p.x.push_back(lo + (hi - lo) * float(i) / n), p.f.push_back(float(cdf[i]));
  return p;
}

class AdaptiveCdf : public Peer {
 public:
  explicit AdaptiveCdf(const Material& m) : m_(m), slices_(std::max(1, m.theta_slices())) {
    for (int k = 0; k < slices_; ++k) build(k);
  }
  std::string name() const override { return "adaptive cdf"; }
  std::size_t bytes() const override {
    std::size_t n = 0;
    for (const Polyline& p : polylines_) n += 2 * sizeof(float) * p.x.size();
    return n;
  }

  PeerSample sample(const Vec3& wo, float, float u1, float u2) const override {
    const int k = nearest_elevation(wo, slices_);
    const float s = marginal(k).invert(u1);
    const float phi = conditional(k, s).invert(u2);
    const float c = 1 - s, sin_t = std::sqrt(std::max(0.0f, s * (2 - s)));
    const Vec3 wi = Turn(wo).to_caller({sin_t * std::cos(phi), sin_t * std::sin(phi), c});
    return finish(m_, wo, wi, pdf(wo, wi));
  }

  float pdf(const Vec3& wo, const Vec3& wi) const override {
    if (!(wi.z > 0)) return 0.0f;
    const Vec3 local = Turn(wo).to_table(wi);
    const float s = std::clamp(1 - local.z, 0.0f, std::nextafter(1.0f, 0.0f)), phi = std::atan2(local.y, local.x);
    const int k = nearest_elevation(wo, slices_);
    return marginal(k).density(s) * conditional(k, s).density(phi);  // dω = ds dφ
  }

 private:
  const Polyline& marginal(int k) const { return polylines_[std::size_t(k) * (kRows + 1)]; }
  const Polyline& conditional(int k, float s) const {
    return polylines_[std::size_t(k) * (kRows + 1) + 1 + std::size_t(std::clamp(int(s * kRows), 0, kRows - 1))];
  }

  void build(int k) {
    const Vec3 wo = table_incident(k, slices_);
    std::vector<double> cells(std::size_t(kRows) * kColumns);
    double total = 0;
    for (int r = 0; r < kRows; ++r)
      for (int c = 0; c < kColumns; ++c) {
        double sum = 0;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            const double s = (r + 0.25 + 0.5 * a) / kRows, phi = -kPi + (c + 0.25 + 0.5 * b) * 2 * kPi / kColumns;
            const double z = 1 - s, st = std::sqrt(std::max(0.0, s * (2 - s)));
            sum += z * luminance(m_.eval(wo, {float(st * std::cos(phi)), float(st * std::sin(phi)), float(z)}));
          }
        total += cells[std::size_t(r) * kColumns + c] = sum / 4;
      }
    const double floor = 1e-3 * (total > 0 ? total : 1.0) / (double(kRows) * kColumns);
    std::vector<double> row_mass(kRows, 0.0);
    std::vector<Polyline> rows;
    for (int r = 0; r < kRows; ++r) {
      std::vector<double> row(cells.begin() + std::ptrdiff_t(r) * kColumns, cells.begin() + std::ptrdiff_t(r + 1) * kColumns);
      for (double& w : row) row_mass[r] += w += floor;
      rows.push_back(compress(row, -kPiF, kPiF));
    }
    polylines_.push_back(compress(row_mass, 0.0f, 1.0f));
    for (Polyline& p : rows) polylines_.push_back(std::move(p));
  }

  const Material& m_;
  int slices_;
  std::vector<Polyline> polylines_;  // a slice: the marginal, then its kRows conditionals
};

}  // namespace

std::unique_ptr<Peer> adaptive_cdf(const Material& material) { return std::make_unique<AdaptiveCdf>(material); }

}  // namespace brdfbake::peers
