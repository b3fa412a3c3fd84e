// The albedo over half vectors: for Schlick's anisotropy at small p (a crest along h.x = 0 that
// narrows to nothing at the mirror direction) it must match a brute-force sum that follows the
// crest; for models without a crest it must agree with the ring quadrature, an independent
// method in other coordinates, and with Lambert's closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "albedo/albedo_quadrature.h"
#include "image/evaluation_image.h"
#include "albedo/half_vector_albedo.h"
#include "model/bake_model.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// Midpoints over (θh, φh): θh = (π/2) u² (fine at h = n), and on each side of the crest
// φh = ±π/2 + (π/2) sinh(8 s)/sinh(8), s uniform in (−1, 1) (fine at the crest).
double albedo_by_half_vector_midpoints(const BrdfModel& brdf, const Dir& wo, int n) {
  const double k = 8;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) / n, theta = 0.5 * kPi * u * u, dtheta = kPi * u / n;
    for (int side = 0; side < 2; ++side)
      for (int j = 0; j < n; ++j) {
        const double s = -1 + 2 * (j + 0.5) / n;
        const double phi = (side ? -0.5 : 0.5) * kPi + 0.5 * kPi * std::sinh(k * s) / std::sinh(k);
        const double dphi = 0.5 * kPi * k * std::cosh(k * s) / std::sinh(k) * 2.0 / n;
        sum += half_vector_integrand(brdf, wo, theta, phi) * std::sin(theta) * dphi * dtheta;
      }
  }
  return sum;
}

TEST(HalfVectorAlbedo, FollowsSchlicksAnisotropyCrestToTheMirrorDirection) {
  const auto material = parse_material(R"({"name": "m", "model": "schlick_single", "params": {"c": 0.2, "r": 0.05, "p": 0.02}})");
  const BrdfModel& brdf = material->brdf;
  ASSERT_TRUE(compiler::has_crest(brdf));
  // Rings about the normal overestimated the first by 1.1 % (0.1043657 against 0.1032726)
  // and underestimated the second by 4.5e-4. The brute force is within 7e-6 at n = 600.
  for (const auto& [theta, phi] : {std::pair{60.0, 90.0}, std::pair{60.0, 45.0}, std::pair{30.0, 90.0}}) {
    const Dir wo = incident_dir(theta, phi);
    std::uint64_t cost = 0, guided_cost = 0;
    const double albedo = compiler::directional_albedo(brdf, wo, false, &cost);
    const double reference = albedo_by_half_vector_midpoints(brdf, wo, 600);
    EXPECT_NEAR(albedo, reference, 3e-5 * reference) << "θ " << theta << " φ " << phi;
    // With the slice's image as the first estimate (no pass of single panels): as close, cheaper.
    const compiler::EvaluationImage image(brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m");
    EXPECT_NEAR(compiler::directional_albedo(brdf, wo, false, &guided_cost, &image), reference, 3e-5 * reference) << "θ " << theta;
    EXPECT_LT(guided_cost, cost) << "θ " << theta << " φ " << phi;
  }
}

// A crest (Ward αx 0.001, αy 0.5: h.x = 0) makes the integrand of the ring pieces a spike at
// the azimuth cut it sits on, here the mirror cut at φo = 90°: the adaptive pass crowds its
// nodes there. Without, it was 2.7e-4 low at 40°, φ 90° (in an 18 × 5-slice bake up to 7.7e-4
// below the thorough rule, which reruns had to catch); now within 1e-5 of the brute force.
TEST(HalfVectorAlbedo, CrowdsItsNodesAtACrestOnACut) {
  const auto material = parse_material(R"({"name": "m", "model": "ward", "params": {"rho_d": 0.2, "rho_s": 0.7, "alpha_x": 0.001, "alpha_y": 0.5}})");
  const BrdfModel& brdf = material->brdf;
  ASSERT_TRUE(compiler::has_crest(brdf));
  for (const auto& [theta, phi] : {std::pair{20.0, 90.0}, std::pair{40.0, 90.0}, std::pair{40.0, 0.0}}) {
    const Dir wo = incident_dir(theta, phi);
    std::uint64_t cost = 0;
    const double albedo = compiler::half_vector_albedo(brdf, wo, false, &cost, nullptr);
    const double reference = albedo_by_half_vector_midpoints(brdf, wo, 800);
    EXPECT_NEAR(albedo, reference, 1e-5 * reference) << "θ " << theta << " φ " << phi << ": " << albedo / reference - 1;
  }
}

// A slice at φ = 90° (wo.x = 0) of a model unchanged by the x mirror integrates the half of
// every ring from φo on, doubled: against the same wo with wo.x = 1e-300 (no symmetry used),
// within 2e-6 and under 0.6× the evaluations (Schlick's crest; a brushed Ashikhmin–Shirley at
// grazing incidence, where every model takes this rule).
TEST(HalfVectorAlbedo, HalvesASliceSymmetricAboutX) {
  const std::pair<const char*, double> cases[] = {
      {R"({"name": "m", "model": "schlick_single", "params": {"c": 0.2, "r": 0.05, "p": 0.02}})", 60.0},
      {R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0.1, "rs": 0.5, "nu": 10, "nv": 3000}})", 89.5}};
  for (const auto& [entry, theta] : cases) {
    const auto material = parse_material(entry);
    const double t = theta * kPi / 180;
    const Dir wo{0, std::sin(t), std::cos(t)}, nudged{1e-300, wo.y, wo.z};
    std::uint64_t half_cost = 0, whole_cost = 0;
    const double half = compiler::half_vector_albedo(material->brdf, wo, false, &half_cost, nullptr);
    const double whole = compiler::half_vector_albedo(material->brdf, nudged, false, &whole_cost, nullptr);
    EXPECT_NEAR(half, whole, 2e-6 * whole) << entry;
    EXPECT_LT(half_cost, 0.6 * whole_cost) << entry;
  }
}

TEST(HalfVectorAlbedo, TakesOverFromRingsWhereALobeIsSqueezedAgainstTheHorizon) {
  // Beyond 88.6° the rings' azimuths cannot crowd to a mirror lobe's width: they overestimated
  // these by 3.3e-4 and 7.5e-2. The brute force is within 6e-6 at n = 1500.
  const std::pair<const char*, double> cases[] = {
      {R"({"name": "m", "model": "ward", "params": {"rho_d": 0, "rho_s": 0.3, "alpha_x": 0.01}})", 89.5},
      {R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0, "rs": 1, "nu": 10000}})", 89.9}};
  for (const auto& [entry, theta] : cases) {
    const auto material = parse_material(entry);
    const BrdfModel& brdf = material->brdf;
    const Dir wo = incident_dir(theta, 0);
    std::uint64_t cost = 0;
    const double albedo = compiler::directional_albedo(brdf, wo, false, &cost);
    const double reference = albedo_by_half_vector_midpoints(brdf, wo, 1500);
    EXPECT_NEAR(albedo, reference, 2e-5 * reference) << entry;
  }
}

TEST(HalfVectorAlbedo, AgreesWithTheRingQuadratureWhereThereIsNoCrest) {
  const char* entries[] = {
      R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.02, "n": 1.5}})",
      R"({"name": "m", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.5, "alpha_x": 0.05}})",
      R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.7, "n": 10000}})",
      R"({"name": "m", "model": "oren_nayar", "params": {"rho": 0.8, "sigma_deg": 30}})"};
  for (const char* entry : entries) {
    const auto material = parse_material(entry);
    const BrdfModel& brdf = material->brdf;
    for (double theta : {0.0, 45.0, 80.0}) {
      const Dir wo = incident_dir(theta, 0);
      std::uint64_t cost = 0;
      const double rings = compiler::directional_albedo(brdf, wo, false, &cost);
      const double half_vectors = compiler::half_vector_albedo(brdf, wo, false, &cost);
      EXPECT_NEAR(half_vectors, rings, 2e-5 * rings) << entry << " θ " << theta;
    }
  }
  // Anisotropic: the lobe stretches along the tangent frame's axes, where rings are cut
  // (without those cuts 3.5e-4 low at 60°).
  const auto brushed_material = parse_material(R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0.1, "rs": 0.5, "nu": 10, "nv": 3000}})");
  const BrdfModel& brushed = brushed_material->brdf;
  for (double theta : {30.0, 60.0}) {
    const Dir wo = incident_dir(theta, 22.5);
    std::uint64_t cost = 0;
    const double rings = compiler::directional_albedo(brushed, wo, false, &cost);
    EXPECT_NEAR(compiler::half_vector_albedo(brushed, wo, false, &cost), rings, 2e-5 * rings) << "θ " << theta;
  }
}

TEST(HalfVectorAlbedo, GivesLambertsAlbedoAtEveryIncidence) {
  const auto material = parse_material(R"({"name": "m", "model": "lambert", "params": {"albedo": 0.6}})");
  const BrdfModel& brdf = material->brdf;
  for (double theta : {0.0, 30.0, 60.0, 85.0, 89.5}) {
    std::uint64_t cost = 0;
    EXPECT_NEAR(compiler::half_vector_albedo(brdf, incident_dir(theta, 10), false, &cost), 0.6, 1e-5 * 0.6) << theta;
  }
}

}  // namespace
}  // namespace brdfbake::test
