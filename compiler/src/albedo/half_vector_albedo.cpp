#include "albedo/half_vector_albedo.h"

#include <algorithm>
#include <cmath>

#include "albedo/gauss_kronrod.h"
#include "model/bake_model.h"

namespace brdfbake::compiler {
namespace {

// Polar coordinates of the half vector, h = (sin θ cos φ, sin θ sin φ, cos θ) about the normal.
// wi = 2 (wo·h) h − wo and dωi = 4 (wo·h) dωh, so the albedo is
//   ∫∫ f(wi, wo) cos θi · 4 (wo·h) · sin θ dφ dθ
// over the half vectors whose wi is above the horizon: the cap θ < (π/2 + θo)/2, whole up
// to θ = (π/2 − θo)/2 and beyond that an arc of φ about wo's azimuth (cos θi > 0 there).
// A ring of half vectors, θ by its sine and cosine (computed once, used at every node).
struct RingAngle {
  double s, c;
};

struct HalfVectorDomain {
  Dir wo;
  double rho_o, phi_o, theta_o;

  // The half-width about φo of the azimuths on the ring θ where cos θi > level (0: the arc
  // above the horizon; π: the whole ring, 0: none). cos θi = 2 (wo·h) cos θ − cos θo, so
  // cos θi > level ⇔ sin θ ρo cos(φ − φo) > (cos θo + level)/(2 cos θ) − cos θ cos θo.
  double half_width(const RingAngle& at, double level) const {
    const double s = at.s, c = at.c;
    const double rhs = (wo.z + level) / (2 * c) - c * wo.z, scale = s * rho_o;
    if (!(scale > 0)) return rhs < 0 ? kPi : 0.0;
    const double cosine = rhs / scale;
    return cosine <= -1 ? kPi : cosine >= 1 ? 0.0 : std::acos(cosine);
  }
};

}  // namespace

double half_vector_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations, const EvaluationImage* image) {
  const BrdfModel::Incident incident = brdf.incident(wo);
  HalfVectorDomain d{wo, std::hypot(wo.x, wo.y), std::atan2(wo.y, wo.x), std::acos(std::clamp(wo.z, -1.0, 1.0))};
  const bool mirrored = slice_mirrored(brdf, wo);  // f(φ) = f(−φ): the half φ ∈ [0, π], doubled
  // f(φ) = f(π − φ) (wo at φo = π/2): the half from φo on, doubled.
  const bool mirrored_x = slice_mirrored_x(brdf, wo);
  std::uint64_t spent = 0;

  // The integrand at (θ, φ) without the sin θ of the outer integral.
  auto value = [&](const RingAngle& at, double phi) {
    ++spent;
    const Dir h{at.s * std::cos(phi), at.s * std::sin(phi), at.c};
    const double oh = dot(wo, h);
    const Dir wi{2 * oh * h.x - wo.x, 2 * oh * h.y - wo.y, 2 * oh * h.z - wo.z};
    if (!(wi.z > 0) || !(oh > 0)) return 0.0;
    return brdf.eval_luminance(wi, incident) * wi.z * 4 * oh;
  };
  // A ring is its arc above the horizon, cut where features of f sit, each piece integrated
  // by `piece(a, b, crowd)`:
  // - at the axes of the tangent frame for an anisotropic model (its lobes stretch along
  //   them; Schlick's crest h.x = 0 is one): Ashikhmin–Shirley nu 10, nv 3000 at 60°, φ 22.5°
  //   was 3.5e-4 low without, a lobe narrow in φ between the first nodes of a whole ring;
  // - where cos θi = cos θo, where reciprocal models switch formula: Ashikhmin–Shirley's
  //   max(ci, co) kinked 7e-4 inside a piece's end, beyond its outermost nodes (2e-4 at 89.5°);
  // - where the arc ends at the horizon f cos θi may vanish like a root (Ward: the square root
  //   of the distance) or turn within a thin band: there the piece is integrated in s with
  //   φ = end ∓ L s² (crowd −1 at a, +1 at b), which crowds nodes at the end and turns a root
  //   smooth (Cook–Torrance m 0.2 at 89.9°: 1.9e-4 without).
  // - a crest's azimuth (h·a = 0 for a crest axis a; the crests here lie on the frame's axes,
  //   which are cut) makes a piece's integrand a spike at its end: crowded there as at the
  //   horizon (Ward αx 0.001, αy 0.5 at 40°, φ 90° was 2.7e-4 low without; over an 18 × 5-slice
  //   bake the first pass fell up to 7.7e-4 below the thorough rule, now 1.8e-7).
  double crest_axes[compiler::kMaxCrestAxes][2];
  const int crests = compiler::crest_axes(brdf, crest_axes);
  const double axis_step = brdf.anisotropic() ? kPi / 2 : crests > 0 ? kPi : 0.0;
  auto on_crest = [&](double phi) {  // h at azimuth φ lies on a crest: h·a = 0
    for (int r = 0; r < crests; ++r)
      if (std::fabs(std::cos(phi) * crest_axes[r][0] + std::sin(phi) * crest_axes[r][1]) < 1e-12) return true;
    return false;
  };
  // Every piece starts as kFirstPanels panels, a floor on the resolution: Cook–Torrance's
  // shadowing min(1, 2 ch co/cd, 2 ch ci/cd) kinks where no cut is, and a kink within a
  // panel's outermost nodes escapes its estimate (m 1 at 89.5°: 4.8e-5 with one panel).
  constexpr int kFirstPanels = 4;
  auto ring = [&](const RingAngle& at, auto&& piece) {
    const double arc = d.half_width(at, 0);
    double lo = d.phi_o - arc, hi = d.phi_o + arc;
    bool horizon_lo = arc < kPi, horizon_hi = arc < kPi;
    if (mirrored) {  // φo is 0 or π; the cut at 0 or π is the mirror, not the horizon
      if (lo < 0) lo = 0, horizon_lo = false;
      if (hi > kPi) hi = kPi, horizon_hi = false;
    }
    if (mirrored_x) lo = d.phi_o, horizon_lo = false;  // the cut at φo is the mirror
    if (!(hi > lo)) return 0.0;
    double cuts[10];
    int n = 0;
    cuts[n++] = lo;
    auto cut_at = [&](double phi) {  // kept sorted (a few cuts: insertion)
      if (!(phi > lo && phi < hi) || n == 9) return;
      int i = n++;
      for (; cuts[i - 1] > phi; --i) cuts[i] = cuts[i - 1];
      cuts[i] = phi;
    };
    if (axis_step > 0)
      for (double cut = kPi / 2 + axis_step * std::ceil((lo - kPi / 2) / axis_step); cut < hi; cut += axis_step) cut_at(cut);
    const double level = d.half_width(at, wo.z);
    if (level > 0 && level < arc) cut_at(d.phi_o - level), cut_at(d.phi_o + level);
    if (n == 1 && horizon_lo && horizon_hi) cuts[n++] = 0.5 * (lo + hi);  // one end each
    cuts[n] = hi;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      if (!(cuts[i + 1] > cuts[i])) continue;
      const bool at_lo = (i == 0 && horizon_lo) || on_crest(cuts[i]), at_hi = (i == n - 1 && horizon_hi) || on_crest(cuts[i + 1]);
      if (at_lo && at_hi) {  // crowded at both ends: two halves
        const double mid = 0.5 * (cuts[i] + cuts[i + 1]);
        sum += piece(cuts[i], mid, -1) + piece(mid, cuts[i + 1], 1);
      } else {
        sum += piece(cuts[i], cuts[i + 1], at_lo ? -1 : at_hi ? 1 : 0);
      }
    }
    return mirrored || mirrored_x ? 2 * sum : sum;
  };
  // ∫_a^b of the ring θ's integrand in the variable of `crowd` (see ring), by `rule(g, from, to)`.
  auto in_piece = [&](const RingAngle& at, double a, double b, int crowd, auto&& rule) {
    auto g = [&](double phi) { return value(at, phi); };
    if (crowd == 0) return rule(g, a, b);
    auto in_s = [&](auto& h, double) { return rule(h, 0.0, 1.0); };
    return crowded_at(a, crowd < 0 ? a : b, b, g, in_s);  // one piece, crowded at its end
  };
  // sin θ times ring θ's integral (the outer integrand), each piece by
  // `rule(g, from, to, share)`, share = the piece's part of the whole circle.
  auto weighted_ring = [&](double theta, auto&& rule) {
    const RingAngle at{std::sin(theta), std::cos(theta)};
    return at.s * ring(at, [&](double p0, double p1, int crowd) {
             return in_piece(at, p0, p1, crowd, [&](auto&& g, double x0, double x1) { return rule(g, x0, x1, (p1 - p0) / (2 * kPi)); });
           });
  };
  const double whole = 0.5 * (kPi / 2 - d.theta_o), end = 0.5 * (kPi / 2 + d.theta_o);
  // Panels in θ: the whole rings, then the rings cut by the horizon, graded geometrically
  // towards where the cutting starts: there the arc's gap opens like sqrt(θ − θc) across
  // whatever lies opposite wo (Ward–Dür αx 0.01 at 60°, φ 90°: its lobe's thin crest, lost
  // within 1e-3 of θc by a panel 0.5 long: 3.2e-5 of the albedo).
  // Where the image shows a peak that a cell cannot hold (peak_cell_mass over kSharpShare of
  // its integral; without an image, always), the whole rings are graded geometrically towards
  // θ = 0 (h = n) as well: a lobe about the mirror direction
  // narrower than their first nodes (Lewis n 10⁶ at normal incidence, 5e-4 rad wide in θh) was
  // missed altogether by one panel over [0, π/4] (albedo 2e-8 against 1).
  constexpr int kGrading = 10, kNormalGrading = 12;
  constexpr double kSharpShare = 0.5;
  const bool sharp = image == nullptr || image->peak_cell_mass() > kSharpShare * image->integral();
  double cuts[kNormalGrading + kGrading + 3];
  int panels = 0;
  cuts[0] = 0;
  if (whole > 0)
    for (int k = sharp ? kNormalGrading : 0; k >= 0; --k) cuts[++panels] = std::ldexp(whole, -k);
  if (end > whole)  // not at normal incidence, where no ring is cut
    for (int k = kGrading; k >= 1; --k) cuts[++panels] = whole + std::ldexp(end - whole, -k);
  cuts[++panels] = end;

  // A first estimate sets the absolute tolerance: the slice image's own integral, or else
  // single K15 panels.
  double rough = image != nullptr ? image->integral() : 0.0;
  auto one_panel = [](auto&& g, double x0, double x1, double) { return kronrod_panel(g, x0, x1).value; };
  auto rough_outer = [&](double theta) { return weighted_ring(theta, one_panel); };
  if (!(rough > 0))
    for (int p = 0; p < panels; ++p) rough += kronrod_panel(rough_outer, cuts[p], cuts[p + 1]).value;
  const double tolerance = std::max((thorough ? 1e-7 : 1e-5) * std::fabs(rough), 1e-14);
  const double ring_tolerance = 0.25 * tolerance / end;  // ∫ sin θ ε dθ over [0, end] ≤ ε end

  double total = 0;
  auto adaptive = [&](auto&& g, double x0, double x1, double share) {
    return adaptive_kronrod(g, x0, x1, ring_tolerance * share, kFirstPanels);
  };
  auto outer = [&](double theta) { return weighted_ring(theta, adaptive); };
  for (int p = 0; p < panels; ++p)
    total += adaptive_kronrod(outer, cuts[p], cuts[p + 1], 0.25 * tolerance * (cuts[p + 1] - cuts[p]) / end);
  *evaluations += spent;
  return total;
}

}  // namespace brdfbake::compiler
