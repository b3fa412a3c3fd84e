#include "albedo/axial_albedo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "model/bake_model.h"
#include "model/cross_section_kinks.h"
#include "image/evaluation_image.h"
#include "albedo/gauss_kronrod.h"

namespace brdfbake::compiler {
namespace {

// The outer integral starts with one panel between kinks, the inner ones with two a piece,
// each piece in a variable that crowds the nodes quadratically towards λ = −λo, where the lobes
// peak (see axial_albedo). Cut at the kinks the outer integrand is smooth, and the K15/G7
// estimate of the error is pessimistic: at 1e-4 the result was within 1.1e-7 of a 1e-10 run for
// Poulin–Fournier over 9 shapes × 42 wo (n 5 … 10⁴). The bake asks 3e-4, within 1.6e-6 of the
// thorough rule over 9 shapes × 55 wo, below the ring rule's worst (docs/accuracy.md).
constexpr int kFirstInnerPanels = 2;
constexpr int kFirstOuterPanels = 1;
constexpr double kTolerance = 3e-4, kThoroughTolerance = 1e-7;
// Cuts closer than this are one: rounding puts a kink of Poulin–Fournier 2e-8 from ψ = 0, and
// the sliver between took a whole outer panel (15 inner integrals). A kink that far inside a
// piece is invisible to its error, and a piece that narrow holds nothing: merging them moved no
// result over 8 shapes × 55 wo by more than 1.2e-13 (docs/performance.md).
constexpr double kMinPiece = 1e-6;

}  // namespace

// With t the axis and û = n × t the direction across it in the surface,
//   wi(ψ, λ) = cos λ (sin ψ û + cos ψ n) + sin λ t,   dωi = cos λ dλ dψ,   cos θi = cos λ cos ψ,
// over the square ψ, λ ∈ (−π/2, π/2) (the upper hemisphere). The outer integral runs over ψ,
// cut at 0, at ±ψo (the floor's mirror direction has ψ = −ψo) and at the model's kinks
// (compiler::cross_section_regime, where its shadows and masking switch); the inner over λ, cut at
// −λo, where the lobes peak, and in q with λ = −λo ± L q² on either side (a lobe of width w
// at −λo is one of width ~sqrt(w/L) in q). A slice symmetric about y = 0 (axis x, wo.y = 0)
// has f even in ψ: the half ψ > 0, doubled; one with wo across the axis has f even in λ (below).
double axial_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations, const EvaluationImage* image) {
  double axis[2] = {1, 0};
  compiler::cross_section_axis(brdf, axis);
  const double tx = axis[0], ty = axis[1];
  const BrdfModel::Incident incident = brdf.incident(wo);
  const double lambda_o = std::asin(std::clamp(wo.x * tx + wo.y * ty, -1.0, 1.0));
  const double psi_o = std::atan2(wo.y * tx - wo.x * ty, wo.z);
  const bool mirrored = slice_mirrored(brdf, wo);
  std::uint64_t spent = 0;

  // f cos θi times dω's cos λ at (ψ, λ), ψ by its cosine and sine and by `at_psi`, the
  // incident restricted to that ψ (what f takes from ψ alone, computed once along the line).
  // Every line of ψ takes the same λ nodes unless its inner rule bisects (1 % of them), so
  // their cosines and sines are kept by the λ's bits, bit for bit what the call would give.
  struct LambdaNode {
    std::uint64_t bits = ~std::uint64_t(0);  // no finite λ has these
    double cos = 0, sin = 0;
  };
  std::array<LambdaNode, 256> lambda_nodes;
  auto value = [&](double cos_psi, double sin_psi, const BrdfModel::Incident& at_psi, double lambda) {
    ++spent;
    std::uint64_t bits;
    std::memcpy(&bits, &lambda, sizeof bits);
    LambdaNode& node = lambda_nodes[(bits * 0x9e3779b97f4a7c15ull) >> 56];
    if (node.bits != bits) node = {bits, std::cos(lambda), std::sin(lambda)};
    const double cl = node.cos, sl = node.sin;
    const double across = cl * sin_psi, z = cl * cos_psi;
    if (!(z > 0)) return 0.0;
    const Dir wi{sl * tx - across * ty, sl * ty + across * tx, z};
    return brdf.eval_luminance(wi, at_psi) * z * cl;
  };
  // The inner integral at ψ, each of its two pieces by `rule(g, from, to)`. A surface of
  // parallel cylinders is its own mirror image across the cross-section plane, so with wo in
  // that plane (λo = 0, to rounding) f is even in λ: one piece, doubled.
  const bool across = std::fabs(lambda_o) < 1e-12;
  auto inner = [&](double psi, auto&& rule) {
    const double c = std::cos(psi), s = std::sin(psi);
    const BrdfModel::Incident at_psi = compiler::cross_section_incident(brdf, incident, psi);
    auto g = [&](double lambda) { return value(c, s, at_psi, lambda); };
    auto in_q = [&](auto& h, double) { return rule(h, 0.0, 1.0); };  // each piece crowded at −λo
    if (across) return 2 * crowded_at(0.0, 0.0, kPi / 2, g, in_q);
    return crowded_at(-kPi / 2, -lambda_o, kPi / 2, g, in_q);
  };
  // Cut at 0, at ±ψo and wherever the model's expression changes along ψ (its kinks).
  // The image found those of the whole half turn already (the same scan), unless mirrored,
  // when only ψ ≥ 0 is scanned (twice as finely).
  const double first = mirrored ? 0.0 : -kPi / 2;
  std::vector<double> candidates = {-std::fabs(psi_o), 0.0, std::fabs(psi_o)};
  const bool image_kinks = !mirrored && image != nullptr && !image->cross_section_kinks().empty();
  const std::vector<double> kinks =
      image_kinks ? image->cross_section_kinks() : cross_section_kinks(brdf, incident, first + kKinkInset, kPi / 2 - kKinkInset);
  candidates.insert(candidates.end(), kinks.begin(), kinks.end());
  std::sort(candidates.begin(), candidates.end());
  std::vector<double> cuts = {first};
  for (double c : candidates)
    if (c > cuts.back() + kMinPiece && c < kPi / 2 - kMinPiece) cuts.push_back(c);
  cuts.push_back(kPi / 2);
  const int pieces = static_cast<int>(cuts.size()) - 1;
  const double span = cuts[pieces] - cuts[0];

  // A first estimate sets the absolute tolerance: the image's own integral (halved with the
  // range when mirrored), or else single K15 panels (3 600 evaluations for the paper's shape).
  auto one_panel = [](auto&& g, double a, double b) { return kronrod_panel(g, a, b).value; };
  auto rough_outer = [&](double psi) { return inner(psi, one_panel); };
  double rough = image != nullptr ? image->integral() * (mirrored ? 0.5 : 1.0) : 0.0;
  if (!(rough > 0))
    for (int p = 0; p < pieces; ++p) rough += kronrod_panel(rough_outer, cuts[p], cuts[p + 1]).value;
  const double tolerance = std::max((thorough ? kThoroughTolerance : kTolerance) * std::fabs(rough), 1e-14);
  // A quarter of the budget to the outer rule, a quarter spread over the inner integrals (two
  // pieces at every ψ); the rest is margin for the estimates.
  const double piece_tolerance = 0.125 * tolerance / span;
  auto adaptive = [&](auto&& g, double a, double b) { return adaptive_kronrod(g, a, b, piece_tolerance, kFirstInnerPanels); };
  auto outer = [&](double psi) { return inner(psi, adaptive); };
  // The pieces that end at ψ = ±π/2 are integrated crowded towards that end (ψ = ±π/2 ∓ L s²).
  // Near the ends the lobe's centre crosses the neighbour's shadow, a steep step: of the paper
  // shape's 2 550 pieces (90 × 5 slices), the 515 that took 3–5 K15 panels were end pieces;
  // crowded, they take fewer at the same worst error (docs/performance.md).
  double total = 0;
  for (int p = 0; p < pieces; ++p) {
    const double a = cuts[p], b = cuts[p + 1], piece_share = 0.25 * tolerance * (b - a) / span;
    const bool from_end = a <= -kPi / 2, to_end = b >= kPi / 2;
    if (!from_end && !to_end) {
      total += adaptive_kronrod(outer, a, b, piece_share, kFirstOuterPanels);
      continue;
    }
    auto in_s = [&](auto& h, double) { return adaptive_kronrod(h, 0.0, 1.0, piece_share, kFirstOuterPanels); };
    total += crowded_at(a, from_end ? a : b, b, outer, in_s);
  }
  *evaluations += spent;
  return mirrored ? 2 * total : total;
}

}  // namespace brdfbake::compiler
