#include "albedo/measured_albedo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "brdfbake/models/gauss_legendre.h"

namespace brdfbake::compiler {
namespace {

constexpr double kThetaDStep = kPi / 2 / models::kMerlThetaD;  // θd and φd bins are 1° wide
constexpr double kPhiDStep = kPi / models::kMerlPhiD;
// The outer rule's panels: 4-point Gauss–Legendre, at most this long in θh. Where two edges
// cross inside a ring (a θd circle and a φd curve) the ring integral kinks, so the rule's error
// falls as the square of the panel length, whatever its order: 0.003 rad kept 54 slices of
// three harsh synthetic tables within 3.5e-5 of 0.0005 rad panels (docs/accuracy.md).
constexpr double kPanelLength = 0.003;

// The edges' trigonometric values, the same for every slice.
struct EdgeTables {
  std::array<double, models::kMerlThetaD> cos_theta_d;  // cos of θd edge j (j ≥ 1)
  std::array<double, models::kMerlPhiD> cos_phi_d, sin_phi_d;
};
const EdgeTables& edge_tables() {
  static const EdgeTables t = [] {
    EdgeTables e{};
    for (int j = 0; j < models::kMerlThetaD; ++j) e.cos_theta_d[j] = std::cos(j * kThetaDStep);
    for (int j = 0; j < models::kMerlPhiD; ++j) e.cos_phi_d[j] = std::cos(j * kPhiDStep), e.sin_phi_d[j] = std::sin(j * kPhiDStep);
    return e;
  }();
  return t;
}

// A point of a ring where the bin changes: its azimuth φ ∈ (0, π] as (sin φ, cos φ) — on that
// half cos φ falls as φ grows, so −cos φ orders the cuts without the angle — and which index
// (kThetaD, kPhiD, kAbove: wi above the horizon) becomes `after`.
enum Index { kThetaD = 0, kPhiD = 1, kAbove = 2, kNothing = 3 };
struct Cut {
  double s, c;
  int what, after;
};

// The angle from (s0, c0) to (s1, c1), both on the upper half circle and in that order. A
// ring's cuts are ~0.01 rad apart, where asin's series of the cross product to x⁹ is exact to
// rounding (the next term, 63x¹¹/2816, is below 1e-16 for |x| < 0.04); atan2 elsewhere.
double angle_between(double s0, double c0, double s1, double c1) {
  const double x = s1 * c0 - c1 * s0, y = c1 * c0 + s1 * s0;
  if (!(std::fabs(x) < 0.04 && y > 0)) return std::atan2(x, y);
  const double x2 = x * x;
  return x * (1 + x2 * (1.0 / 6 + x2 * (3.0 / 40 + x2 * (5.0 / 112 + x2 * (35.0 / 1152)))));
}

// The integral over one ring of half vectors, h = (sin θh cos φ, sin θh sin φ, cos θh), for
// wo = (sin θo, 0, cos θo). With k = wo·h = b + a cos φ (a = sin θo sin θh, b = cos θo cos θh):
// cos θd = k, wi.z = 2 k cos θh − cos θo, and the difference vector's azimuth (wi about h,
// the reader's rotations) is ψ, that of (X, Y) = (cos θo sin θh − sin θo cos θh cos φ,
// sin θo sin φ), folded to [0, π). The ring is cut where a bin index or the horizon changes;
// each cut says which index changes and to what, so every piece's bin follows from the first
// piece's without another direction's angles.
class Ring {
 public:
  Ring(const models::Merl& table, double theta_o, double theta_h)
      : table_(table), so_(std::sin(theta_o)), co_(std::cos(theta_o)), sh_(std::sin(theta_h)), ch_(std::cos(theta_h)),
        a_(so_ * sh_), b_(co_ * ch_), linear_part_(4 * sh_ * (2 * ch_ * (b_ * b_ + 0.5 * a_ * a_) - co_ * b_)),
        theta_h_bin_(std::clamp(int(std::sqrt(theta_h / (kPi / 2)) * models::kMerlThetaH), 0, models::kMerlThetaH - 1)) {}

  // ∫ f(wi, wo) cos θi · 4 (wo·h) sin θh dφ over φ ∈ (−π, π]; adds the pieces looked up. The
  // mirror φ → −φ keeps θd and wi.z and turns ψ into −ψ, folded π − ψ: φd bin i becomes
  // 179 − i (at normal incidence ψ = 0 = −ψ: bin 0 both). So the half φ ∈ (0, π) is cut, and
  // each piece counts both bins.
  double integral(std::vector<Cut>* cuts, std::uint64_t* evaluations) const {
    collect_cuts(cuts);
    // The first piece's indices at its middle, the half angle of its end.
    const double c_first = cuts->front().c;
    State state = state_at(std::sqrt(std::max(0.0, 0.5 * (1 - c_first))), std::sqrt(std::max(0.0, 0.5 * (1 + c_first))));
    double total = 0, s_previous = 0, c_previous = 1, t_previous = 0;  // from φ = 0
    for (const Cut& cut : *cuts) {
      const double t = periodic_part(cut.s, cut.c);
      if (state.index[kAbove]) {
        const std::size_t row = models::merl_offset(theta_h_bin_, state.index[kThetaD], 0);
        const int mirror = so_ > 0 ? models::kMerlPhiD - 1 - state.index[kPhiD] : state.index[kPhiD];
        const double f = table_.luminance_at(row + state.index[kPhiD]) + table_.luminance_at(row + mirror);
        total += f * (linear_part_ * angle_between(s_previous, c_previous, cut.s, cut.c) + t - t_previous);
        *evaluations += 2;
      }
      s_previous = cut.s, c_previous = cut.c, t_previous = t;
      if (cut.what != kNothing) state.index[cut.what] = cut.after;
    }
    return total;
  }

 private:
  // The indices of the piece a cut begins: θd bin, φd bin, and whether wi is above the horizon.
  struct State {
    int index[3];
  };

  // The indices at φ = atan2(s, c), by the formulas above: for wi above the horizon, what
  // models::merl_bin finds (below it, where the reader's angles differ, they only seed the
  // pieces that follow).
  State state_at(double sin_phi, double cos_phi) const {
    const double k = b_ + a_ * cos_phi;
    const double x = co_ * sh_ - so_ * ch_ * cos_phi, y = so_ * sin_phi;
    double psi = std::atan2(y, x);
    if (psi < 0) psi += kPi;
    if (psi > kPi - models::kMerlFoldSnap) psi = 0;  // as merl_bin folds
    State s{};
    s.index[kThetaD] = std::clamp(int(std::acos(std::clamp(k, -1.0, 1.0)) / (kPi / 2) * models::kMerlThetaD), 0, models::kMerlThetaD - 1);
    s.index[kPhiD] = std::clamp(int(psi / kPi * models::kMerlPhiD), 0, models::kMerlPhiD - 1);
    s.index[kAbove] = 2 * k * ch_ - co_ > 0;
    return s;
  }

  static void add(std::vector<Cut>* cuts, double s, double c, int what, int after) { cuts->push_back({s, c, what, after}); }

  // Every φ in (0, π) where an index changes, sorted, closed by φ = π.
  void collect_cuts(std::vector<Cut>* cuts) const {
    const EdgeTables& e = edge_tables();
    cuts->clear();
    // On (0, π), k = b + a cos φ falls as φ grows: θd rises, wi.z falls.
    auto add_cosine_root = [&](double k, int what, int after) {  // b + a cos φ = k
      const double c = (k - b_) / a_;
      if (std::fabs(c) < 1) add(cuts, std::sqrt(1 - c * c), c, what, after);
    };
    if (a_ > 0) {
      add_cosine_root(co_ / (2 * ch_), kAbove, 0);  // the horizon
      for (int j = 1; j < models::kMerlThetaD; ++j) add_cosine_root(e.cos_theta_d[j], kThetaD, j);
    }
    if (so_ > 0)
      for (int j = 1; j < models::kMerlPhiD; ++j) add_phi_d_roots(cuts, e.cos_phi_d[j], e.sin_phi_d[j], j);
    std::sort(cuts->begin(), cuts->end(), [](const Cut& p, const Cut& q) { return p.c > q.c; });  // φ ascending
    cuts->push_back({0.0, -1.0, kNothing, 0});  // φ = π
  }

  // ψ ≡ e (mod π) where Y cos e − X sin e = A sin φ + B cos φ − C = 0: (sin φ, cos φ) =
  // (C (A, B) ± D (B, −A)) / R² with R² = A² + B², D² = R² − C². Crossing e, the folded ψ
  // becomes edge j's bin if ψ rises with φ there (X Y' − Y X' > 0), else the bin below.
  // Near-double roots are skipped: the piece between them is negligible, and their order
  // could not be trusted.
  void add_phi_d_roots(std::vector<Cut>* cuts, double cos_e, double sin_e, int j) const {
    const double A = so_ * cos_e, B = so_ * ch_ * sin_e, C = co_ * sh_ * sin_e;
    const double r2 = A * A + B * B, d2 = r2 - C * C;
    if (!(d2 > 1e-24 * r2)) return;
    const double d = std::sqrt(d2);
    for (const double sign : {1.0, -1.0}) {
      const double s = (C * A + sign * d * B) / r2, c = (C * B - sign * d * A) / r2;
      if (!(s > 0)) continue;  // the other half is the mirror's
      const double x = co_ * sh_ - so_ * ch_ * c, y = so_ * s;
      const bool rising = x * so_ * c - y * so_ * ch_ * s > 0;
      add(cuts, s, c, kPhiD, rising ? j : j - 1);
    }
  }

  // ∫ 4 sin θh k (2 k cos θh − cos θo) dφ from 0 to φ, with ∫ k = bφ + a sin φ and
  // ∫ k² = b²φ + 2ab sin φ + a² (φ + sin φ cos φ) / 2, is linear_part_ · φ + periodic_part(sin φ, cos φ).
  double periodic_part(double s, double c) const { return 4 * sh_ * s * (2 * ch_ * (2 * a_ * b_ + 0.5 * a_ * a_ * c) - co_ * a_); }

  const models::Merl& table_;
  double so_, co_, sh_, ch_, a_, b_, linear_part_;
  int theta_h_bin_;
};

// The θh where the ring integral jumps or has a square-root end: the θh bin edges, and where
// an edge's curve touches a ring — a θd circle about wo (θh = |θo ± θd|), a φd curve (the
// angle at h of the triangle n, wo, h is at most asin(sin θo / sin θh), so sin θh =
// sin θo / sin e) or the horizon's curve (θh = π/4 ∓ θo/2; none is above π/4 + θo/2).
// Sorted, from 0 to that limit.
std::vector<double> theta_h_breaks(double theta_o) {
  const double top = std::min(kPi / 2, kPi / 4 + theta_o / 2);
  std::vector<double> breaks = {0.0, top, kPi / 4 - theta_o / 2};
  for (int j = 1; j < models::kMerlThetaH; ++j) breaks.push_back(double(j) * j / (models::kMerlThetaH * models::kMerlThetaH) * kPi / 2);
  for (int j = 1; j < models::kMerlThetaD; ++j)
    breaks.insert(breaks.end(), {theta_o + j * kThetaDStep, std::fabs(theta_o - j * kThetaDStep)});
  const EdgeTables& e = edge_tables();
  for (int j = 1; j < models::kMerlPhiD; ++j)
    if (std::sin(theta_o) < e.sin_phi_d[j]) breaks.push_back(std::asin(std::sin(theta_o) / e.sin_phi_d[j]));
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [&](double t) { return !(t >= 0 && t <= top); }), breaks.end());
  std::sort(breaks.begin(), breaks.end());
  return breaks;
}

}  // namespace

double measured_albedo(const models::Merl& table, const Dir& wo, std::uint64_t* evaluations) {
  const double theta_o = std::acos(std::clamp(wo.z, -1.0, 1.0));
  const std::vector<double> breaks = theta_h_breaks(theta_o);
  thread_local std::vector<Cut> cuts;
  double total = 0;
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    const double lo = breaks[i - 1], length = breaks[i] - lo;
    if (!(length > 1e-12)) continue;
    // θh = lo + length · S(s), S(s) = 3s² − 2s³: a square root at either end becomes smooth in s.
    const int panels = std::max(1, int(std::ceil(length / kPanelLength)));
    for (int p = 0; p < panels; ++p)
      for (int k = 0; k < 4; ++k) {
        const double s = (p + 0.5 * (1 + models::kGauss4Nodes[k])) / panels;
        const double theta_h = lo + length * s * s * (3 - 2 * s), jacobian = 6 * length * s * (1 - s) / panels;
        total += 0.5 * models::kGauss4Weights[k] * jacobian * Ring(table, theta_o, theta_h).integral(&cuts, evaluations);
      }
  }
  return total;
}

}  // namespace brdfbake::compiler
