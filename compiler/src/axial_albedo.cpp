#include "axial_albedo.h"

#include <algorithm>
#include <cmath>

#include "evaluation_image.h"
#include "gauss_kronrod.h"

namespace brdfbake::compiler {
namespace {

// Every piece of either integral starts as this many panels, a floor on the resolution (a kink
// between a panel's outermost node and its end escapes the estimate): 2 inner and 4 outer kept
// Poulin–Fournier within 4.4e-6 of a 1e-8 run at 0°…89.9°, where 1 inner or 2 outer gave 1.1e-5.
constexpr int kFirstInnerPanels = 2;
constexpr int kFirstOuterPanels = 4;

}  // namespace

// With t the axis and û = n × t the direction across it in the surface,
//   wi(ψ, λ) = cos λ (sin ψ û + cos ψ n) + sin λ t,   dωi = cos λ dλ dψ,   cos θi = cos λ cos ψ,
// over the square ψ, λ ∈ (−π/2, π/2) (the upper hemisphere). The outer integral runs over ψ,
// cut at 0 and at ±ψo (the floor's mirror direction has ψ = −ψo); the inner over λ, cut at
// −λo, where the lobes peak. A slice symmetric about y = 0 (axis x, wo.y = 0) has f even in ψ:
// the half ψ > 0, doubled; one with wo across the axis has f even in λ (below).
double axial_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations) {
  double axis[2] = {1, 0};
  brdf.cross_section_axis(axis);
  const double tx = axis[0], ty = axis[1];
  const BrdfModel::Incident incident = brdf.incident(wo);
  const double lambda_o = std::asin(std::clamp(wo.x * tx + wo.y * ty, -1.0, 1.0));
  const double psi_o = std::atan2(wo.y * tx - wo.x * ty, wo.z);
  const bool mirrored = slice_mirrored(brdf, wo);
  std::uint64_t spent = 0;

  // f cos θi times dω's cos λ at (ψ, λ), ψ by its cosine and sine.
  auto value = [&](double cos_psi, double sin_psi, double lambda) {
    ++spent;
    const double cl = std::cos(lambda), sl = std::sin(lambda);
    const double across = cl * sin_psi, z = cl * cos_psi;
    if (!(z > 0)) return 0.0;
    const Dir wi{sl * tx - across * ty, sl * ty + across * tx, z};
    return brdf.eval_luminance(wi, incident) * z * cl;
  };
  // The inner integral at ψ, each of its two pieces by `rule(g, from, to)`. A surface of
  // parallel cylinders is its own mirror image across the cross-section plane, so with wo in
  // that plane (λo = 0, to rounding) f is even in λ: one piece, doubled.
  const bool across = std::fabs(lambda_o) < 1e-12;
  auto inner = [&](double psi, auto&& rule) {
    const double c = std::cos(psi), s = std::sin(psi);
    auto g = [&](double lambda) { return value(c, s, lambda); };
    if (across) return 2 * rule(g, 0.0, kPi / 2);
    return rule(g, -kPi / 2, -lambda_o) + rule(g, -lambda_o, kPi / 2);
  };
  double cuts[5];
  int pieces = 0;
  cuts[0] = mirrored ? 0.0 : -kPi / 2;
  for (double c : {-std::fabs(psi_o), 0.0, std::fabs(psi_o)})
    if (c > cuts[pieces] + 1e-12 && c < kPi / 2) cuts[++pieces] = c;
  cuts[++pieces] = kPi / 2;
  const double span = cuts[pieces] - cuts[0];

  // A first estimate with single K15 panels sets the absolute tolerance.
  auto one_panel = [](auto&& g, double a, double b) { return kronrod_panel(g, a, b).value; };
  auto rough_outer = [&](double psi) { return inner(psi, one_panel); };
  double rough = 0;
  for (int p = 0; p < pieces; ++p) rough += kronrod_panel(rough_outer, cuts[p], cuts[p + 1]).value;
  const double tolerance = std::max((thorough ? 1e-7 : 1e-5) * std::fabs(rough), 1e-14);
  // A quarter of the budget to the outer rule, a quarter spread over the inner integrals (two
  // pieces at every ψ); the rest is margin for the estimates.
  const double piece_tolerance = 0.125 * tolerance / span;
  auto adaptive = [&](auto&& g, double a, double b) { return adaptive_kronrod(g, a, b, piece_tolerance, kFirstInnerPanels); };
  auto outer = [&](double psi) { return inner(psi, adaptive); };
  double total = 0;
  for (int p = 0; p < pieces; ++p)
    total += adaptive_kronrod(outer, cuts[p], cuts[p + 1], 0.25 * tolerance * (cuts[p + 1] - cuts[p]) / span, kFirstOuterPanels);
  *evaluations += spent;
  return mirrored ? 2 * total : total;
}

}  // namespace brdfbake::compiler
