// The albedo about a cylinder axis (Poulin–Fournier): against a brute-force sum in other
// coordinates where rings about the normal were 6.3e-3 high, and against the thorough
// ring (or, at grazing wo, half-vector) quadrature across cylinder shapes, tangents and
// incidences, including a slice symmetric about y = 0 (half the ψ range, doubled) and wo
// across the axis (half the λ range, doubled).
#include <gtest/gtest.h>

#include <cmath>

#include "albedo/albedo_quadrature.h"
#include "albedo/axial_albedo.h"
#include "image/evaluation_image.h"
#include "albedo/half_vector_albedo.h"
#include "model/bake_model.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(AxialAlbedo, MatchesABruteForceWhereRingsAboutTheNormalWereHigh) {
  // n 10⁴ at 80°, φ 112.5°: the ring quadrature gave 0.6144726 (thorough: 0.6144726); midpoint
  // sums give 0.6106150 in (t = sqrt(cos θ), φ) at 1000², 2000² and 4000² (within 2e-8), and in
  // the axial coordinates at 2000² and 4000².
  const auto material = parse_material(
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.05, "ks": 0.95, "n": 10000, "spacing": 1, "height": 0}})");
  const BrdfModel& brdf = material->brdf;
  ASSERT_TRUE(compiler::cross_section_axis(brdf, nullptr));
  const Dir wo = incident_dir(80, 112.5);
  constexpr int kN = 1000;
  double brute = 0;
  for (int i = 0; i < kN; ++i) {
    const double t = (i + 0.5) / kN, z = t * t, r = std::sqrt(1 - z * z);
    for (int j = 0; j < kN; ++j) {
      const double phi = (j + 0.5) * 2 * kPi / kN;
      brute += brdf.eval_luminance(Dir{r * std::cos(phi), r * std::sin(phi), z}, wo) * z * 2 * t;
    }
  }
  brute *= 2 * kPi / (double(kN) * kN);
  std::uint64_t cost = 0;
  EXPECT_NEAR(compiler::directional_albedo(brdf, wo, false, &cost), brute, 1e-5 * brute);
}

TEST(AxialAlbedo, AgreesWithTheThoroughRingAndHalfVectorRules) {
  const char* materials[] = {
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.3, "ks": 0.6, "n": 40, "spacing": 0.5, "height": 0, "tangent_deg": 30}})",
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.1, "ks": 0.9, "n": 1000, "spacing": 2, "height": -0.5, "tangent_deg": -20}})",
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.8, "ks": 0.2, "n": 5, "spacing": 0, "height": 0.9}})"};
  int mirrored = 0;
  for (const char* entry : materials) {
    const auto material = parse_material(entry);
    const BrdfModel& brdf = material->brdf;
    double axis[2];
    ASSERT_TRUE(compiler::cross_section_axis(brdf, axis));
    const double across_deg = std::atan2(axis[1], axis[0]) * 180 / kPi + 90;  // wo across the axis
    for (const auto& [theta, phi] : {std::pair{0.0, 0.0}, {45.0, 0.0}, {80.0, 60.0}, {89.9, 150.0}, {60.0, across_deg}}) {
      const Dir wo = incident_dir(theta, phi);
      mirrored += compiler::slice_mirrored(brdf, wo);
      std::uint64_t cost = 0;
      const double axial = compiler::axial_albedo(brdf, wo, false, &cost);
      // The rings cannot crowd to a lobe squeezed against the horizon: beyond 88.6° the
      // half-vector rule is the independent one. (For n 10⁴ the rings are off at mid angles
      // too, 5.2e-4 at 80°, φ 90°, where the thorough half-vector rule agrees with this one.)
      const double reference = 2 * wo.z < 0.05 ? compiler::half_vector_albedo(brdf, wo, true, &cost)
                                               : compiler::ring_albedo(brdf, wo, true, &cost);
      EXPECT_NEAR(axial, reference, 1e-5 * reference) << entry << " θ " << theta << " φ " << phi;
    }
  }
  EXPECT_GE(mirrored, 2);  // the tall cylinders along x at φ 0
}

// Cut at the kinks of its shadows (cross_section_regime) the rule's 1e-4 error estimate is far
// from its error: against its own thorough run (1e-7) within 2e-7, across shapes and incidences.
// Without the cuts it is 1e-5 off (checked). Likewise with the slice's image as first estimate.
TEST(AxialAlbedo, CutAtTheShadowsKinksItIsFarWithinItsEstimate) {
  const char* materials[] = {
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.5, "ks": 0.5, "n": 50, "spacing": 0.5, "height": 0}})",
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.2, "ks": 0.8, "n": 200, "spacing": 0.3, "height": 0.6, "tangent_deg": 40}})"};
  for (const char* entry : materials) {
    const auto material = parse_material(entry);
    for (const auto& [theta, phi] : {std::pair{10.0, 0.0}, {40.0, 45.0}, {70.0, 100.0}, {85.0, 30.0}}) {
      const Dir wo = incident_dir(theta, phi);
      std::uint64_t cost = 0, alone = 0, guided = 0;
      const double thorough = compiler::axial_albedo(material->brdf, wo, true, &cost);
      EXPECT_NEAR(compiler::axial_albedo(material->brdf, wo, false, &alone), thorough, 2e-7 * thorough)
          << entry << " θ " << theta << " φ " << phi;
      // The slice's image supplies the first estimate instead of a pass of single panels.
      const compiler::EvaluationImage image(material->brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m");
      EXPECT_NEAR(compiler::axial_albedo(material->brdf, wo, false, &guided, &image), thorough, 2e-7 * thorough)
          << entry << " θ " << theta << " φ " << phi;
      EXPECT_LT(guided, alone) << entry << " θ " << theta << " φ " << phi;
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
