// SliceSampler::one_evaluation: its density integrates to one over the hemisphere (the disk's
// share of every leaf accounted for), a sample reports the pdf of its own direction bit for
// bit, and the weight never exceeds the slice's envelope (it is g / q, q ∝ the leaf's bound).
// That its samples follow that density is OneEvaluationChiSquare's test; that the mean weight
// is the albedo, Consistency's.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/random.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// Whole slices (the brushed Ward–Dür at φ 37°, between azimuth slices), half slices (the
// isotropic models' mirror across y = 0) and a lobe heavy at the rim (Ward's 1/sqrt(cos θ)).
const char* kMaterials[] = {
    R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}})",
    R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})",
    R"({"name": "copper", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.25, "f0": 0.6}})",
    R"({"name": "brushed", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3, "variant": "duer"}})",
};

TEST(OneEvaluationSampler, TheDensityIntegratesToOne) {
  TempDir dir;
  const std::string path = bake_json(dir, library_json({kMaterials[0], kMaterials[1], kMaterials[2], kMaterials[3]}));
  for (const SliceChoice choice : {SliceChoice::nearest, SliceChoice::blend}) {
    const auto lib = open_library(path, choice, SliceSampler::one_evaluation);
    for (std::size_t i = 0; i < lib->size(); ++i)
      for (const double theta : {0.0, 30.5, 87.0}) {
        // A 2000² grid: the leaves' edges cost it ~1e-5 (4000² agreed with it).
        const Material& m = lib->material(i);
        const Vec3 wo = incident(theta, 37);
        const double integral = pdf_integral_over_disk([&](const Vec3& wi) { return double(m.pdf(wo, wi)); }, 2000);
        EXPECT_NEAR(integral, 1.0, 3e-4) << lib->material(i).name() << " θ " << theta << (choice == SliceChoice::blend ? " blend" : "");
      }
  }
}

TEST(OneEvaluationSampler, ASampleReportsThePdfOfItsDirectionAndAWeightWithinTheEnvelope) {
  TempDir dir;
  const std::string path = bake_json(dir, library_json({kMaterials[0], kMaterials[1], kMaterials[2], kMaterials[3]}));
  const auto nearest = open_library(path, SliceChoice::nearest, SliceSampler::one_evaluation);
  const auto blend = open_library(path, SliceChoice::blend, SliceSampler::one_evaluation);
  detail::Pcg32 rng(41);
  for (std::size_t i = 0; i < nearest->size(); ++i) {
    const Material& m = nearest->material(i);
    // At a slice's own direction (θ 30°, φ 0) the nearest slice serves it: w = g / q there, and
    // q ≥ g / envelope wherever the slice draws (its leaf's bound is ≥ g; the alias table's
    // shares raise the bounds by at most 1/65535).
    const SliceInfo slice = m.slice_info(std::size_t(30) * m.phi_slices());
    ASSERT_NEAR(slice.theta, 30 * kPi / 180, 1e-6);
    for (int k = 0; k < 20000; ++k) {
      const BsdfSample s = m.sample(incident(30), float(rng.next_double()), float(rng.next_double()));
      ASSERT_TRUE(s.ok()) << m.name();
      EXPECT_LE(luminance(s.weight), slice.envelope * (1 + 1e-4)) << m.name();
      ASSERT_EQ(s.pdf, m.pdf(incident(30), s.wi)) << m.name();
    }
    const Material& b = blend->material(i);
    for (int k = 0; k < 20000; ++k) {
      const Vec3 wo = incident(rng.next_double() * 89, rng.next_double() * 360);
      const BsdfSample s = b.sample(wo, UniformSource(rng));
      ASSERT_TRUE(s.ok()) << b.name();
      ASSERT_EQ(s.pdf, b.pdf(wo, s.wi)) << b.name();
      const double expected = luminance(b.eval(wo, s.wi)) * s.wi.z / s.pdf;
      // f at grazing pairs is ill-conditioned: the weight and eval may round differently, as
      // for rejection.
      ASSERT_NEAR(luminance(s.weight), expected, 2e-4 * expected) << b.name();
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
