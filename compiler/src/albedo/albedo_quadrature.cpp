#include "albedo/albedo_quadrature.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "brdfbake/models/gauss_legendre.h"
#include "albedo/axial_albedo.h"
#include "albedo/gauss_kronrod.h"
#include "albedo/half_vector_albedo.h"
#include "albedo/measured_albedo.h"
#include "model/bake_model.h"

namespace brdfbake::compiler {
namespace {

constexpr int kPanels = 32;          // uniform panels in t (8 radii each), plus the graded ones
constexpr int kGrading = 12;         // finest graded panel: 2^-12 of a uniform one
// The adaptive rule in t's place (analytic models, first pass): its K15/G7 estimates are
// pessimistic where f is smooth, less so where it kinks (Cook–Torrance's masking; the coupled
// model's albedo table when it was linear in cos θ): at 1e-5 a few slices came out 1.9e-5 off.
// At 3e-6, over the stress catalogue (θo 0°…88° at 9 angles, every azimuth slice, production
// images) against the thorough half-vector rule: largest error 1.0e-5 (Ward–Dür αx 0.01 at 7°),
// no other slice over 5e-6, for a third of the fixed radii's evaluations (docs/accuracy.md).
constexpr double kAdaptiveTolerance = 3e-6;
constexpr int kFirstRadialPanels = 2;
constexpr int kMinAzimuths = 32;     // first trapezoid of every ring
// An anisotropic lobe crosses a ring at an azimuth no node need sit on: with 32 and 64 nodes
// both straddling it, their difference can vanish by chance (Ward–Dür αx 0.01, αy 0.3 at 30°:
// 2.0e-4 of the albedo missed). Starting at 64 costs 3 % more evaluations over the stress
// catalogue and leaves 6e-6.
constexpr int kMinAnisotropicAzimuths = 64;
constexpr int kThoroughAzimuths = 512;  // first trapezoid of every ring in a thorough pass
constexpr int kMaxAzimuths = 2048;   // finest (kMinAzimuths · 2^6)
constexpr double kThoroughTolerance = 1e-7;
// The densest crowding of azimuths at the mirror direction (1/kMinCrowd times the mean): more
// would starve the rest of a ring of nodes. It falls short of a lobe's ~cos θo width beyond
// 2 cos θo < kMinCrowd (θo > 88.6°), where analytic models are integrated over the half vector.
constexpr double kMinCrowd = 0.05;
// See directional_albedo. EvaluationImage::peak_cell_mass takes the default depth's cell
// whatever the image's resolution: the rings' resolution does not grow with the tree's.
constexpr double kSpikeShare = 0.5;
// A ring's nodes all below this share of the image's peak of g on it have missed a lobe. Only
// gross misses: near the rim a cell spans a wide range of θ (g = 2 cos θ f grows inwards), so
// the image's value on a ring can exceed the ring's own maximum severalfold.
constexpr double kMissedPeak = 0.1;

// Azimuth nodes of the finest ring, u_j = −π + 2πj/kMaxAzimuths; coarser rings take every
// 2^k-th, so each doubling adds only the midpoints.
struct AzimuthNodes {
  double cos_phi[kMaxAzimuths], sin_phi[kMaxAzimuths], jacobian[kMaxAzimuths];
};
thread_local AzimuthNodes nodes;
// tan(u_j / 2) for j ≥ 1, the same for every slice (u_0 = −π: infinite, handled apart).
const std::vector<double>& half_angle_tangents() {
  static const std::vector<double> t = [] {
    std::vector<double> v(kMaxAzimuths, 0.0);
    for (int j = 1; j < kMaxAzimuths; ++j) v[j] = std::tan(0.5 * (-kPi + j * 2 * kPi / kMaxAzimuths));
    return v;
  }();
  return t;
}
// One ring (a radius of either rule): its azimuth sum so far, value, last change and current stride.
struct Ring {
  double r, z, weight, sum, value, change, seen;  // seen: the largest f at its nodes
  int stride;
};
thread_local std::vector<double> scratch_cuts;
thread_local std::vector<Ring> scratch_rings;

}  // namespace

double directional_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                          const EvaluationImage* image) {
  // Measured data is constant on its bins, integrated piece by piece (measured_albedo.h).
  if (const models::Merl* table = compiler::measured_table(brdf)) return measured_albedo(*table, wo, evaluations);
  // Parallel cylinders' kinks are lines about their axis (rings crossed them at every radius).
  if (compiler::cross_section_axis(brdf, nullptr)) return axial_albedo(brdf, wo, thorough, evaluations, image);
  // Over the half vector a crest keeps its width, and so does a lobe squeezed against the
  // horizon at grazing wo (Ward α 0.01 at 89.5°: 3.3e-4 high on rings; Ashikhmin–Shirley
  // n 10⁴ at 89.9°: 7.5e-2).
  // The thorough pass (a bake's rerun where the first pass and the image disagree) takes it
  // for every analytic model, and so does a lobe narrower than the rings resolve: it sits at
  // h = n there, where the rule grades its nodes. Cook–Torrance m 0.001 at 85° gave 1.084 on
  // rings (thorough too) against a brute-force sum over h of 0.6283 (half-vector rule 0.62826),
  // m 0.002 0.9 % high at 62° where the image's estimates let the first pass stand, and an RGB
  // Cook–Torrance with m 0.001 in one channel 3.7 % high at 71°. Such a lobe is one a cell
  // cannot hold: its peak bound times a cell's area exceeds kSpikeShare of the rings' albedo
  // (m 0.002: 7 at 57°, 270 at 88°; that RGB material 0.64–2.5).
  if (compiler::has_crest(brdf) || thorough || 2 * wo.z < kMinCrowd) return half_vector_albedo(brdf, wo, thorough, evaluations, image);
  const double rings = ring_albedo(brdf, wo, thorough, evaluations, image);
  const bool spike = image != nullptr && image->peak_cell_mass() > kSpikeShare * rings;
  return spike ? half_vector_albedo(brdf, wo, thorough, evaluations, image) : rings;
}

// A crest thinner than the image's cells (compiler::has_crest) leaves the image's integral no
// check on the half-vector rule, which follows the crest: over 24 random crest materials (Ward,
// Ashikhmin–Shirley, Schlick; 481 slices of 10 × 4) its first pass was within 1.4e-5 of the
// thorough rule, to which the image's disagreement had sent 44 of 54 slices of
// Ashikhmin–Shirley nu 1, nv 10⁶ (half its bake's evaluations). Poulin–Fournier's streak, on the
// axial rule, keeps the check: that rule's first pass was 8e-5 off.
bool image_checks_albedo(const BrdfModel& brdf) {
  const bool crest_over_half_vectors = compiler::has_crest(brdf) && !compiler::cross_section_axis(brdf, nullptr);
  return !compiler::piecewise_constant(brdf) && !crest_over_half_vectors;
}

namespace {

// The rings of one slice: azimuth nodes crowded at the mirror azimuth (in the thread's `nodes`:
// one Rings at a time a thread), the two first nested trapezoids of a ring, and its doubling
// until the error estimate fits a budget.
class Rings {
 public:
  Rings(const BrdfModel& brdf, const Dir& wo, bool thorough, const EvaluationImage* image)
      : brdf_(brdf), incident_(brdf.incident(wo)), mirrored_(slice_mirrored(brdf, wo) || slice_mirrored_x(brdf, wo)),
        first_azimuths_(thorough ? kThoroughAzimuths : brdf.anisotropic() ? kMinAnisotropicAzimuths : kMinAzimuths),
        guide_(brdf.anisotropic() ? image : nullptr) {  // isotropic lobes peak where nodes crowd
    // Azimuths crowd around the mirror azimuth φ_wo + π: at grazing wo a reflection lobe is
    // only ~cos θo wide there (Ward α = 0.1 at 88°: 0.007 rad). The circle map
    // φ = φc + 2 atan(crowd · tan(u/2)), u uniform, is smooth and periodic, so the trapezoid rule in u
    // keeps its spectral accuracy; it is 1/crowd times denser at φc. Each node carries dφ/du.
    const double crowd = std::clamp(2 * wo.z, kMinCrowd, 1.0);
    const double centre = std::atan2(wo.y, wo.x) + kPi, cos_c = std::cos(centre), sin_c = std::sin(centre);
    // With x = crowd · tan(u/2), φ − φc = 2 atan x has cosine (1 − x²)/(1 + x²) and sine
    // 2x/(1 + x²): the nodes' directions without an arctangent, sine or cosine each (those were
    // 5 % of a brushed Ward–Dür bake's instructions).
    const std::vector<double>& tangents = half_angle_tangents();
    nodes.cos_phi[0] = -cos_c, nodes.sin_phi[0] = -sin_c, nodes.jacobian[0] = 1 / crowd;  // the map's limit at u = −π
    for (int j = 1; j < kMaxAzimuths; ++j) {
      const double tu = tangents[j], x = crowd * tu, inv = 1 / (1 + x * x);
      const double c = (1 - x * x) * inv, sn = 2 * x * inv;
      nodes.cos_phi[j] = cos_c * c - sin_c * sn, nodes.sin_phi[j] = sin_c * c + cos_c * sn;
      nodes.jacobian[j] = crowd * (1 + tu * tu) * inv;
    }
  }

  // The ring t = sqrt(cos θ) after its first two nested trapezoids: their finer value, and
  // the change from the coarser one as its error estimate.
  Ring start(double t, double weight) {
    Ring g;
    g.z = t * t, g.r = std::sqrt(std::max(0.0, 1 - g.z * g.z)), g.weight = weight, g.seen = 0;
    g.stride = kMaxAzimuths / first_azimuths_;
    g.sum = sum(g, 0, g.stride);
    const double coarse = g.sum * 2 * kPi / first_azimuths_;
    g.sum += sum(g, g.stride / 2, g.stride);
    g.stride /= 2;
    g.value = g.sum * 2 * kPi * g.stride / kMaxAzimuths;
    g.change = std::fabs(g.value - coarse);
    return g;
  }
  // Doubles the ring's azimuths (down to stride `finest`) while its weighted error estimate
  // exceeds `budget`, or while its nodes have missed the image's peak.
  void refine(Ring& g, double budget) {
    while (g.stride > 1 && (g.weight * g.change > budget || missed_peak(g, budget))) {
      g.sum += sum(g, g.stride / 2, g.stride);
      g.stride /= 2;
      const double finer = g.sum * 2 * kPi * g.stride / kMaxAzimuths;
      g.change = std::fabs(finer - g.value);
      g.value = finer;
    }
  }
  std::uint64_t spent() const { return spent_; }

 private:
  double node_value(Ring& g, int j) {
    const double f = brdf_.eval_luminance(Dir{g.r * nodes.cos_phi[j], g.r * nodes.sin_phi[j], g.z}, incident_);
    g.seen = std::max(g.seen, f);
    return nodes.jacobian[j] * f;
  }
  // For wo in the plane y = 0 (or x = 0) of a mirror-symmetric model, nodes j and
  // kMaxAzimuths − j are mirror images across that plane (the centre lies in it), and every
  // stride's node set is closed under that: the half j ≤ kMaxAzimuths/2 is evaluated, the inner
  // nodes counted twice.
  double sum(Ring& g, int first, int stride) {
    double total = 0;
    if (!mirrored_) {
      for (int j = first; j < kMaxAzimuths; j += stride) total += node_value(g, j);
      spent_ += (kMaxAzimuths - first + stride - 1) / stride;
      return total;
    }
    for (int j = first; j <= kMaxAzimuths / 2; j += stride, ++spent_)
      total += (j == 0 || j == kMaxAzimuths / 2 ? 1 : 2) * node_value(g, j);
    return total;
  }
  // Nodes below kMissedPeak of the image's peak on the ring, where that peak over the whole ring
  // would matter: the lobe lies between them, and the error estimate cannot see it.
  bool missed_peak(const Ring& g, double budget) const {
    if (guide_ == nullptr) return false;
    const double to_g = disk_function_value(guide_->map(), Dir{0, 0, g.z}, 1.0);  // g = f · to_g on the ring
    const double peak = guide_->ring_peak(g.z, g.seen * to_g / kMissedPeak);
    return g.seen * to_g < kMissedPeak * peak && g.weight * 2 * kPi * peak / to_g > budget;
  }

  const BrdfModel& brdf_;
  const BrdfModel::Incident incident_;
  const bool mirrored_;
  const int first_azimuths_;
  const EvaluationImage* guide_;
  std::uint64_t spent_ = 0;
};

// Fixed radii: Gauss–Legendre panels in t, uniform, plus panels graded geometrically towards
// the mirror elevation t_m = sqrt(cos θo) (from both sides) and towards t = 1 (the normal),
// where lobes concentrate, down to 2^-kGrading of a panel: a lobe far narrower than a panel
// (exponents of 10⁴) is resolved. Every ring is then doubled until its error estimate,
// weighted by the ring's share of the integral, is within an equal slice of the tolerance.
// The thorough pass (512 azimuths to start, 100× tighter) takes this rule: it has no error
// estimate in t, but misses nothing wider than the spacing of its radii.
double fixed_radii(Rings& rings, const Dir& wo, double tolerance) {
  std::vector<double>& cuts = scratch_cuts;
  cuts.clear();
  for (int p = 0; p <= kPanels; ++p) cuts.push_back(double(p) / kPanels);
  const double tm = std::sqrt(std::max(wo.z, 0.0));
  for (const auto& [point, side] : {std::pair{tm, -1.0}, {tm, 1.0}, {1.0, -1.0}})
    for (int k = 0; k <= kGrading; ++k) {
      const double level = point + side * std::ldexp(1.0 / kPanels, -k);
      if (level > 0 && level < 1) cuts.push_back(level);
    }
  cuts.push_back(tm);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return b - a < 1e-12; }), cuts.end());

  std::vector<Ring>& started = scratch_rings;
  started.clear();
  double total = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double a = cuts[p], b = cuts[p + 1];
    for (int k = 0; k < 8; ++k) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * models::kGauss8Nodes[k];
      const Ring g = rings.start(t, 0.5 * (b - a) * models::kGauss8Weights[k] * 2 * t * (t * t));
      total += g.weight * g.value;
      started.push_back(g);
    }
  }
  const double budget = std::max(tolerance * std::fabs(total), 1e-14) / double(started.size());  // 1e-14: an albedo of ~0
  total = 0;
  for (Ring& g : started) {
    rings.refine(g, budget);
    total += g.weight * g.value;
  }
  return total;
}

// Adaptive radii, in u = (2/π) asin t (t = sin(πu/2), cos θ = t²): near the horizon u is
// proportional to t, which keeps f cos θ dω smooth where f ~ 1/sqrt(cos θ) (Ward) or 1/cos θ
// (Ward–Dür); near the normal it is proportional to θ, where in t a lobe about the normal is a
// boundary layer of width ~θ²/4. The pieces [0, um] and [um, 1] about the mirror elevation are
// each crowded quadratically towards um (crowded_at): `rule(g, L)` integrates a piece of length
// L; `ring_in_u(u)` is a ring times its weight in u.
template <class RingInU, class Rule>
double about_mirror_elevation(const Dir& wo, RingInU&& ring_in_u, Rule&& rule) {
  const double um = 2 / kPi * std::asin(std::sqrt(std::clamp(wo.z, 0.0, 1.0)));
  return crowded_at(0.0, um, 1.0, ring_in_u, rule);
}
// The ring at u, weighted by cos θ dz/du.
Ring ring_at(Rings& rings, double u) {
  const double t = std::sin(0.5 * kPi * u);
  return rings.start(t, t * t * 0.5 * kPi * std::sin(kPi * u));
}

// Adaptive Gauss–Kronrod in s from kFirstRadialPanels panels a piece, every node a ring doubled
// until its share of the error fits; `estimate` (the albedo to within a few per cent) scales the
// absolute tolerances.
double adaptive_radii(Rings& rings, const Dir& wo, double estimate) {
  const double tolerance = std::max(kAdaptiveTolerance * std::fabs(estimate), 1e-14);
  // On a ring's value times its weight in u, whose nodes' weights add up to ~1: the rings'
  // errors stay within the tolerance. Rings a kink crosses (Cook–Torrance's masking) converge
  // slowly; a quarter of it cost Cook–Torrance 1.4× the evaluations for the same errors.
  const double ring_budget = tolerance;
  auto ring_in_u = [&](double u) {
    Ring g = ring_at(rings, u);
    rings.refine(g, ring_budget);
    return g.weight * g.value;
  };
  return about_mirror_elevation(wo, ring_in_u, [&](auto& in_s, double length) {
    return adaptive_kronrod(in_s, 0.0, 1.0, 0.5 * tolerance * length, kFirstRadialPanels);
  });
}

// A first estimate for those tolerances where there is no image: one Kronrod panel a piece,
// its rings at their first trapezoids.
double rough_radii(Rings& rings, const Dir& wo) {
  auto ring_in_u = [&](double u) {
    const Ring g = ring_at(rings, u);
    return g.weight * g.value;
  };
  return about_mirror_elevation(wo, ring_in_u, [](auto& in_s, double) { return kronrod_panel(in_s, 0.0, 1.0).value; });
}

}  // namespace

double ring_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations, const EvaluationImage* image) {
  Rings rings(brdf, wo, thorough, image);
  double albedo = 0;
  if (thorough) {
    albedo = fixed_radii(rings, wo, kThoroughTolerance);
  } else {
    // The image's integral, or where there is none (or it saw nothing) the rough pass, as the
    // axial and half-vector rules do.
    double estimate = image != nullptr ? image->integral() : 0.0;
    if (!(estimate > 0)) estimate = rough_radii(rings, wo);
    albedo = adaptive_radii(rings, wo, estimate);
  }
  *evaluations += rings.spent();
  return albedo;
}

}  // namespace brdfbake::compiler
