// The directional albedo quadrature: a slice of a mirror-symmetric model whose wo lies in the
// plane y = 0 is integrated from one half of every ring. Rotating wo about the normal leaves
// the albedo of an isotropic model unchanged, so the half-ring result must agree with the
// full-ring one at a rotated wo to the quadrature's tolerance, at a little over half the cost.
// A narrow anisotropic lobe that crosses grazing rings away from the mirror azimuth slips
// between the first nodes of those rings; the slice's evaluation image shows it and the rings
// are refined.
#include <gtest/gtest.h>

#include <cmath>

#include "albedo/albedo_quadrature.h"
#include "image/evaluation_image.h"
#include "albedo/half_vector_albedo.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(AlbedoQuadrature, HalfRingsForASymmetricSliceMatchFullRingsAtARotatedIncidence) {
  int compared = 0;
  for (const CatalogueEntry& c : analytic_catalogue()) {
    if (c.anisotropic || c.expensive) continue;
    const auto material = parse_material(c.json);
    const BrdfModel& brdf = material->brdf;
    ASSERT_TRUE(brdf.mirror_symmetric()) << c.name;
    for (double theta : {0.3, 1.0, 1.45}) {
      const double s = std::sin(theta), z = std::cos(theta);
      std::uint64_t half_cost = 0, full_cost = 0;
      const double half = compiler::directional_albedo(brdf, Dir{s, 0, z}, false, &half_cost);
      const double full = compiler::directional_albedo(brdf, Dir{s * std::cos(0.7), s * std::sin(0.7), z}, false, &full_cost);
      EXPECT_NEAR(half, full, 3e-5 * full) << c.name << " θ=" << theta;
      EXPECT_LT(double(half_cost), 0.6 * double(full_cost)) << c.name << " θ=" << theta;
      ++compared;
    }
  }
  EXPECT_GE(compared, 30);
}

// Brute-force ∫ f cos dω by the midpoint rule in (t = sqrt(cos θ), φ), n × 4n cells.
double albedo_by_midpoints(const BrdfModel& brdf, const Dir& wo, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) / n, z = t * t, r = std::sqrt(1 - z * z);
    for (int j = 0; j < 4 * n; ++j) {
      const double phi = (j + 0.5) * 2 * kPi / (4 * n);
      sum += brdf.eval_luminance(Dir{r * std::cos(phi), r * std::sin(phi), z}, wo) * z * 2 * t;
    }
  }
  return sum * 2 * kPi / (4.0 * n * n);
}

// ∫ f cos θi dωi over half vectors h (wi = 2 (wo·h) h − wo, dωi = 4 (wo·h) dωh), midpoints in
// t with θh = (π/2) t³ (crowded at h = n, where a mirror-like lobe sits) and n_phi in φh.
double albedo_over_half_vectors(const BrdfModel& brdf, const Dir& wo, int n_t, int n_phi) {
  double sum = 0;
  for (int k = 0; k < n_t; ++k) {
    const double t = (k + 0.5) / n_t, theta = kPi / 2 * t * t * t, dtheta = kPi / 2 * 3 * t * t / n_t;
    for (int p = 0; p < n_phi; ++p) {
      const double phi = (p + 0.5) * 2 * kPi / n_phi;
      sum += half_vector_integrand(brdf, wo, theta, phi) * std::sin(theta) * dtheta;
    }
  }
  return sum * 2 * kPi / n_phi;
}

// Lobes narrower than a cell of the image (and than the rings' nodes): Cook–Torrance m 0.001
// on rings gave 1.084 at 85° against 0.6283 and was 0.2 % high at 38° (the bake's cross-check
// let it stand); Lewis n 10⁶ at normal incidence, 5e-4 rad wide in θh, fell between the first
// nodes of the half-vector rule (2e-8 against 1). With the bake's image, as a slice calls it.
TEST(AlbedoQuadrature, ALobeNarrowerThanACellIsIntegratedOverTheHalfVector) {
  const std::pair<const char*, double> cases[] = {
      {R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.001}})", 85.263},
      {R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.001}})", 37.895},
      {R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.002}})", 61.579},
      {R"({"name": "m", "model": "lewis", "params": {"kd": 0, "ks": 1, "n": 1000000}})", 0.0}};
  for (const auto& [entry, theta] : cases) {
    const auto material = parse_material(entry);
    const Dir wo = incident_dir(theta);
    const compiler::EvaluationImage image(material->brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m",
                                          compiler::EvaluationImage::coarsest_resolution_for(5));
    std::uint64_t cost = 0;
    const double albedo = compiler::directional_albedo(material->brdf, wo, false, &cost, &image);
    const double reference = albedo_over_half_vectors(material->brdf, wo, 3000, 400);
    EXPECT_NEAR(albedo, reference, 1e-5 * reference) << entry << " θ " << theta;
  }
}

TEST(AlbedoQuadrature, TheImageFindsANarrowAnisotropicLobeBetweenTheNodesOfGrazingRings) {
  // Ward–Dür αx 0.01, αy 0.3 at θ 60°, φ 45°: the thin lobe crosses the rings obliquely and
  // without the image the rings returned 0.5025175, 3.9e-3 below the integral. (A bake now
  // takes the half-vector rule for this crest, αx < Ward::kCrestAlpha; the rings still serve
  // other narrow anisotropic lobes, and this is the case that shows their guidance.)
  const auto material = parse_material(R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})");
  const BrdfModel& brdf = material->brdf;
  const double theta = kPi / 3, phi = kPi / 4;
  const Dir wo{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
  const compiler::EvaluationImage image(brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m");
  std::uint64_t cost = 0;
  const double unguided = compiler::ring_albedo(brdf, wo, false, &cost);
  const double guided = compiler::ring_albedo(brdf, wo, false, &cost, &image);
  const double reference = albedo_by_midpoints(brdf, wo, 1000);  // 0.50448486 (2e-8 from 3000 and 6000)
  EXPECT_GT(std::fabs(unguided - reference), 1e-4 * reference) << "the case no longer needs the image";
  EXPECT_NEAR(guided, reference, 1e-5 * reference);
}

TEST(AlbedoQuadrature, AnAnisotropicLobeBetweenTheFirstNodesIsNotMissedByChance) {
  // Ward–Dür αx 0.01, αy 0.3 at θ 30° in the plane y = 0: started at 32 azimuths a ring, the
  // 32- and 64-node sums of some rings agreed by chance and the rings stopped 2.0e-4 low (the
  // rings themselves: a bake takes the half-vector rule for this crest, as above).
  const auto material = parse_material(R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})");
  const BrdfModel& brdf = material->brdf;
  const Dir wo{std::sin(kPi / 6), 0, std::cos(kPi / 6)};
  const compiler::EvaluationImage image(brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m");
  std::uint64_t cost = 0;
  const double albedo = compiler::ring_albedo(brdf, wo, false, &cost, &image);
  const double thorough = compiler::ring_albedo(brdf, wo, true, &cost, &image);  // 512 azimuths to start
  EXPECT_NEAR(albedo, thorough, 1e-5 * thorough);
}

// The first pass's adaptive radii against the thorough half-vector rule (independent of any
// radii): slices where the fixed radii were 1.2e-5 (Cook–Torrance m 0.02 at 88°) and 2.5e-5
// (Ward–Dür αx 0.01 at 80°, φ 67.5°) off, a lobe about the normal (Lewis n 10⁴ at 0°: without
// the change to u, the nodes in t stepped over it and the rule returned 0), and the coupled
// model's narrow lobe there (1.1e-5 off with the error estimate set at 1e-5 instead of 3e-6).
TEST(AlbedoQuadrature, AdaptiveRadiiMatchTheThoroughHalfVectorRule) {
  const std::pair<const char*, std::pair<double, double>> cases[] = {
      {R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.02, "n": 1.5}})", {88.0, 0.0}},
      {R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})", {80.0, 67.5}},
      {R"({"name": "m", "model": "lewis", "params": {"kd": 0, "ks": 1, "n": 10000}})", {0.0, 0.0}},
      {R"({"name": "m", "model": "coupled", "params": {"rd": 0.8, "f0": 0.04, "roughness": 0.03}})", {0.0, 0.0}}};
  for (const auto& [entry, angles] : cases) {
    const auto material = parse_material(entry);
    const Dir wo = incident_dir(angles.first, angles.second);
    const compiler::EvaluationImage image(material->brdf, wo, material->spec.disk_map, compiler::EvaluationImage::resolution_for(5), "m");
    std::uint64_t cost = 0;
    const double rings = compiler::ring_albedo(material->brdf, wo, false, &cost, &image);
    const double reference = compiler::half_vector_albedo(material->brdf, wo, true, &cost);
    EXPECT_NEAR(rings, reference, 1e-5 * reference) << entry << " θ " << angles.first;
  }
}

}  // namespace
}  // namespace brdfbake::test
