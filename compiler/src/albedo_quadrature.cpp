#include "albedo_quadrature.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "brdfbake/models/gauss_legendre.h"
#include "axial_albedo.h"
#include "half_vector_albedo.h"

namespace brdfbake::compiler {
namespace {

constexpr int kPanels = 32;          // uniform panels in t (8 radii each), plus the graded ones;
constexpr int kMeasuredPanels = 64;  // measured data is piecewise constant: Gauss–Legendre gains
constexpr int kMeasuredStride = 4;   // nothing across its bin edges, many fixed points do (64·8
                                     // radii × 512 azimuths; adaptivity would chase every edge)
constexpr int kGrading = 12;         // finest graded panel: 2^-12 of a uniform one
constexpr int kMinGrading = 2;       // graded levels always taken (then as deep as needed)
constexpr double kFlat = 0.01;       // rings this close to the point's: no finer levels
constexpr int kMinAzimuths = 32;     // first trapezoid of every ring
// An anisotropic lobe crosses a ring at an azimuth no node need sit on: with 32 and 64 nodes
// both straddling it, their difference can vanish by chance (Ward–Dür αx 0.01, αy 0.3 at 30°:
// 2.0e-4 of the albedo missed). Starting at 64 costs 3 % more evaluations over the stress
// catalogue and leaves 6e-6.
constexpr int kMinAnisotropicAzimuths = 64;
constexpr int kThoroughAzimuths = 512;  // first trapezoid of every ring in a thorough pass
constexpr int kMaxAzimuths = 2048;   // finest (kMinAzimuths · 2^6)
constexpr double kTolerance = 1e-5;  // relative error aimed at for the albedo
constexpr double kThoroughTolerance = 1e-7;
// The densest crowding of azimuths at the mirror direction (1/kMinCrowd times the mean): more
// would starve the rest of a ring of nodes. It falls short of a lobe's ~cos θo width beyond
// 2 cos θo < kMinCrowd (θo > 88.6°), where analytic models are integrated over the half vector.
constexpr double kMinCrowd = 0.05;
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
// One Gauss–Legendre radius: its azimuth sum so far, value, last change and current stride.
struct Ring {
  double r, z, weight, sum, value, change, seen;  // seen: the largest f at its nodes
  int stride;
};
thread_local std::vector<double> scratch_cuts;
thread_local std::vector<Ring> scratch_rings;

}  // namespace

double directional_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                          const EvaluationImage* image) {
  // Parallel cylinders' kinks are lines about their axis (rings crossed them at every radius).
  if (brdf.cross_section_axis(nullptr)) return axial_albedo(brdf, wo, thorough, evaluations);
  // Over the half vector a ridge keeps its width, and so does a lobe squeezed against the
  // horizon at grazing wo (Ward α 0.01 at 89.5°: 3.3e-4 high on rings; Ashikhmin–Shirley
  // n 10⁴ at 89.9°: 7.5e-2); measured data keeps its fixed rule.
  if (brdf.has_ridge() || (2 * wo.z < kMinCrowd && !brdf.piecewise_constant()))
    return half_vector_albedo(brdf, wo, thorough, evaluations);
  return ring_albedo(brdf, wo, thorough, evaluations, image);
}

double ring_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations, const EvaluationImage* image) {
  // Azimuths crowd around the mirror azimuth φ_wo + π: at grazing wo a reflection lobe is
  // only ~cos θo wide there (Ward α = 0.1 at 88°: 0.007 rad). The circle map
  // φ = φc + 2 atan(crowd · tan(u/2)), u uniform, is smooth and periodic, so the trapezoid rule in u
  // keeps its spectral accuracy; it is 1/crowd times denser at φc. Each node carries dφ/du.
  const double crowd = std::clamp(2 * wo.z, kMinCrowd, 1.0);
  const double centre = std::atan2(wo.y, wo.x) + kPi;
  for (int j = 0; j < kMaxAzimuths; ++j) {
    const double u = -kPi + j * 2 * kPi / kMaxAzimuths;
    double phi, jac;
    if (j == 0) {  // u = −π: tan(u/2) is infinite; the map's limit
      phi = centre - kPi, jac = 1 / crowd;
    } else {
      const double tu = std::tan(0.5 * u);
      phi = centre + 2 * std::atan(crowd * tu);
      jac = crowd * (1 + tu * tu) / (1 + crowd * crowd * tu * tu);
    }
    nodes.cos_phi[j] = std::cos(phi), nodes.sin_phi[j] = std::sin(phi), nodes.jacobian[j] = jac;
  }
  std::uint64_t spent = 0;
  const BrdfModel::Incident incident = brdf.incident(wo);
  auto node_value = [&](Ring& g, int j) {
    const double f = brdf.eval_luminance(Dir{g.r * nodes.cos_phi[j], g.r * nodes.sin_phi[j], g.z}, incident);
    g.seen = std::max(g.seen, f);
    return nodes.jacobian[j] * f;
  };
  // For wo in the plane y = 0 of a mirror-symmetric model, nodes j and kMaxAzimuths − j are
  // mirror images (the centre is then π or 2π), and every stride's node set is closed under
  // that: the half j ≤ kMaxAzimuths/2 is evaluated, the inner nodes counted twice.
  const bool mirrored = slice_mirrored(brdf, wo);
  auto ring_sum = [&](Ring& g, int first, int stride) {
    double sum = 0;
    if (!mirrored) {
      for (int j = first; j < kMaxAzimuths; j += stride) sum += node_value(g, j);
      spent += (kMaxAzimuths - first + stride - 1) / stride;
      return sum;
    }
    for (int j = first; j <= kMaxAzimuths / 2; j += stride, ++spent)
      sum += (j == 0 || j == kMaxAzimuths / 2 ? 1 : 2) * node_value(g, j);
    return sum;
  };

  // Every ring (a Gauss–Legendre radius) starts with two nested trapezoids in u; their
  // difference estimates the coarser one's error. Rings are then doubled until that estimate,
  // weighted by the ring's share of the integral, is within an equal slice of the tolerance:
  // the total error stays ≤ kTolerance · albedo, and smooth rings stop early.
  // Panels in t: uniform, plus panels graded geometrically towards the mirror elevation
  // t_m = sqrt(cos θo) (from both sides) and towards t = 1 (the normal), where lobes
  // concentrate, down to 2^-kGrading of a panel: a lobe far narrower than a panel (exponents
  // of 10⁴) is resolved. Only as deep as the function has structure there: from level
  // kMinGrading on, a sequence ends one level after the first whose ring is within kFlat of the
  // ring at its point (first trapezoids of both), where finer panels would refine a flat
  // stretch; a lobe narrower than that level keeps it going. Over the stress catalogue (0°–88°)
  // −22 % of the evaluations, errors against the thorough pass still within the tolerance
  // (largest 1.1e-5, was 7.1e-6: fewer rings, each a larger share). Measured data and the
  // thorough pass grade to the finest level.
  std::vector<double>& cuts = scratch_cuts;
  cuts.clear();
  const bool measured = brdf.piecewise_constant();
  const int panels = measured ? kMeasuredPanels : kPanels, finest = measured ? kMeasuredStride : 1;
  const int first_azimuths = thorough ? kThoroughAzimuths : brdf.anisotropic() ? kMinAnisotropicAzimuths : kMinAzimuths;
  for (int p = 0; p <= panels; ++p) cuts.push_back(double(p) / panels);
  const double tm = std::sqrt(std::max(wo.z, 0.0));
  // The ring t = sqrt(cos θ) after its first two nested trapezoids: their finer value, and
  // the change from the coarser one as its error estimate.
  auto start_ring = [&](double t, double weight) {
    Ring g;
    g.z = t * t, g.r = std::sqrt(std::max(0.0, 1 - g.z * g.z)), g.weight = weight, g.seen = 0;
    g.stride = kMaxAzimuths / first_azimuths;
    g.sum = ring_sum(g, 0, g.stride);
    const double coarse = g.sum * 2 * kPi / first_azimuths;
    g.sum += ring_sum(g, g.stride / 2, g.stride);
    g.stride /= 2;
    g.value = g.sum * 2 * kPi * g.stride / kMaxAzimuths;
    g.change = std::fabs(g.value - coarse);
    return g;
  };
  auto first_value = [&](double t) { return start_ring(t, 0).value; };
  for (const auto& [point, side] : {std::pair{tm, -1.0}, {tm, 1.0}, {1.0, -1.0}}) {
    auto level = [&, point = point, side = side](int k) { return point + side * std::ldexp(1.0 / kPanels, -k); };
    int deepest = kGrading;
    if (!measured && !thorough && (side < 0 ? point > 0 : point < 1)) {
      const double at_point = first_value(point);
      for (int k = kMinGrading; k < kGrading; ++k) {
        if (!(level(k) > 0 && level(k) < 1)) continue;
        const double v = first_value(level(k));
        if (std::fabs(v - at_point) <= kFlat * std::max(std::fabs(at_point), std::fabs(v))) {
          deepest = k + 1;
          break;
        }
      }
    }
    for (int k = 0; k <= deepest; ++k)
      if (level(k) > 0 && level(k) < 1) cuts.push_back(level(k));
  }
  cuts.push_back(tm);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return b - a < 1e-12; }), cuts.end());

  std::vector<Ring>& rings = scratch_rings;
  rings.clear();
  double total = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double a = cuts[p], b = cuts[p + 1];
    for (int k = 0; k < 8; ++k) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * models::kGauss8Nodes[k];
      const Ring g = start_ring(t, 0.5 * (b - a) * models::kGauss8Weights[k] * 2 * t * (t * t));
      total += g.weight * g.value;
      rings.push_back(g);
    }
  }
  const double tolerance = thorough ? kThoroughTolerance : kTolerance;
  const double budget = std::max(tolerance * std::fabs(total), 1e-14) / double(rings.size());  // 1e-14: an albedo of ~0
  // Nodes below kMissedPeak of the image's peak on the ring, where that peak over the whole ring
  // would matter: the lobe lies between them, and the error estimate cannot see it.
  const EvaluationImage* guide = brdf.anisotropic() ? image : nullptr;  // isotropic lobes peak where nodes crowd
  auto missed_peak = [&](const Ring& g) {
    if (guide == nullptr) return false;
    const double to_g = disk_function_value(guide->map(), Dir{0, 0, g.z}, 1.0);  // g = f · to_g on the ring
    const double peak = guide->ring_peak(g.z, g.seen * to_g / kMissedPeak);
    return g.seen * to_g < kMissedPeak * peak && g.weight * 2 * kPi * peak / to_g > budget;
  };
  total = 0;
  for (Ring& g : rings) {
    while (g.stride > finest && (measured || g.weight * g.change > budget || missed_peak(g))) {
      g.sum += ring_sum(g, g.stride / 2, g.stride);
      g.stride /= 2;
      const double finer = g.sum * 2 * kPi * g.stride / kMaxAzimuths;
      g.change = std::fabs(finer - g.value);
      g.value = finer;
    }
    total += g.weight * g.value;
  }
  *evaluations += spent;
  return total;
}

}  // namespace brdfbake::compiler
