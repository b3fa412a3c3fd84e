// sample, pdf and eval agree sample by sample, and the mean weight is the albedo, for either
// slice choice and either slice sampler.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/random.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// ∫ f cos dω by a midpoint rule in (sqrt(cos θ), φ), independent of the baked data. With
// cos θ = t², dω = 2t dt dφ, and f ~ 1/sqrt(cos θ) at the rim (Ward) becomes smooth in t.
double albedo_by_quadrature(const Material& m, const Vec3& wo, int nz, int np) {
  double sum = 0;
  for (int i = 0; i < nz; ++i) {
    const double t = (i + 0.5) / nz, z = t * t, r = std::sqrt(1 - z * z);
    for (int j = 0; j < np; ++j) {
      const double phi = (j + 0.5) * 2 * kPi / np;
      sum += luminance(m.eval(wo, Vec3{float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)})) * z * 2 * t;
    }
  }
  return sum * 2 * kPi / (double(nz) * np);
}

// Samples of m at wo: finite unit directions whose pdf is pdf(wo, wi) and whose weight is
// eval · cos / pdf, with a mean weight equal to `albedo` (4 standard errors + 0.3 %).
void expect_consistent(const Material& m, const Vec3& wo, double albedo, detail::Pcg32& rng, const std::string& what) {
  const int n = 100000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const BsdfSample s = m.sample(wo, float(rng.next_double()), float(rng.next_double()));
    ASSERT_TRUE(s.ok()) << what;
    const double len = std::sqrt(double(s.wi.x) * s.wi.x + double(s.wi.y) * s.wi.y + double(s.wi.z) * s.wi.z);
    ASSERT_NEAR(len, 1.0, 1e-5) << what;
    ASSERT_GT(s.wi.z, 0.0f) << what;
    ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0) << what;
    const float pdf = m.pdf(wo, s.wi);
    // Single precision: Mitsuba allows 1e-2 here; near the horizon one ulp of wi moves the pdf ~1e-5.
    ASSERT_NEAR(s.pdf, pdf, 2e-4 * pdf) << what;
    const Rgb f = m.eval(wo, s.wi);
    const double expected_weight = luminance(f) * s.wi.z / pdf;
    const double w = luminance(s.weight);
    ASSERT_TRUE(std::isfinite(w) && w >= 0) << what;
    ASSERT_NEAR(w, expected_weight, 2e-4 * expected_weight) << what;
    sum += w;
    sum2 += w * w;
  }
  const double mean = sum / n, stderr_ = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
  EXPECT_NEAR(mean, albedo, 4 * stderr_ + 3e-3 * albedo) << what;
}

class Consistency : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(Consistency, PdfWeightAndEvalAgreeAndTheMeanWeightIsTheAlbedo) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  const std::string path = bake_json(dir, library_json({c.json}));
  const auto nearest = open_library(path, SliceChoice::nearest), blend = open_library(path, SliceChoice::blend);
  const auto one_nearest = open_library(path, SliceChoice::nearest, SliceSampler::one_evaluation);
  const auto one_blend = open_library(path, SliceChoice::blend, SliceSampler::one_evaluation);
  detail::Pcg32 rng(99);
  // 89.2°: served by a 90-slice bake's last slice (89°), normalised over half vectors.
  for (double theta : {0.0, 30.0, 45.5, 75.25, 88.0, 89.2}) {
    const Vec3 wo = incident(theta, 23);
    const int grid = c.expensive ? 600 : 1500;  // the µs-per-evaluation models get a coarser grid
    const double albedo = albedo_by_quadrature(*nearest->find(c.name), wo, grid, grid);
    const std::string what = c.name + " θ=" + std::to_string(theta);
    expect_consistent(*nearest->find(c.name), wo, albedo, rng, what + " nearest");
    expect_consistent(*blend->find(c.name), wo, albedo, rng, what + " blend");
    expect_consistent(*one_nearest->find(c.name), wo, albedo, rng, what + " one evaluation, nearest");
    expect_consistent(*one_blend->find(c.name), wo, albedo, rng, what + " one evaluation, blend");
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, Consistency, ::testing::ValuesIn(analytic_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(Sampling, BelowTheHorizonAndNonFiniteInputsAreReportedFailures) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[2].json})));
  const Material& m = lib->material(0);
  for (const Vec3 wo : {Vec3{0, 0, -1}, Vec3{1, 0, 0}, Vec3{NAN, 0, 1}, Vec3{0, 0, INFINITY}}) {
    const BsdfSample s = m.sample(wo, 0.3f, 0.7f);
    EXPECT_EQ(s.status, SampleStatus::below_horizon);
    EXPECT_EQ(s.pdf, 0.0f);
    EXPECT_EQ(m.pdf(wo, Vec3{0, 0, 1}), 0.0f);
    BsdfSample batch[4];
    EXPECT_EQ(m.sample_batch(wo, 1, batch, 4), 0u);
  }
  EXPECT_EQ(m.pdf(incident(30), Vec3{0, 0, -1}), 0.0f);
  // The fixed-dimension entry is a deterministic function of (wo, u).
  const BsdfSample a = m.sample(incident(33), 0.25f, 0.5f), b = m.sample(incident(33), 0.25f, 0.5f);
  EXPECT_EQ(a.wi.x, b.wi.x);
  EXPECT_EQ(a.wi.y, b.wi.y);
  EXPECT_EQ(a.pdf, b.pdf);
}

// With the nearest slice, a wo exactly on a stored slice's direction, or on one of its images
// under the material's symmetries (a half turn, the mirror about its axis), is served by that
// slice: every sample's weight f(wo, wi) cos / pdf = f cos / (f cos / I) is the slice's albedo I.
// A slice chosen wrongly, or a mirror applied on one side only, spreads the weights. Brushed
// Ward–Dür, 6 × 3 stored slices (0°, 45°, 90°), with its axis turned 0.4 rad (Poulin–Fournier's
// tangent is the model that turns it; Ward's is at 0, so the 0 case is the other material).
TEST(Sampling, AnAnisotropicSlicesOwnDirectionAndItsImagesAreServedByThatSlice) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json(
      {R"({"name": "w", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3, "variant": "duer"}})",
       R"({"name": "p", "model": "poulin_fournier", "params": {"n": 20, "tangent_deg": 22.918311805232928}})"},
      R"({"slices": 6, "phi_slices": 8})")));
  for (std::size_t k = 0; k < lib->size(); ++k) {
    const Material& m = lib->material(k);
    ASSERT_EQ(m.phi_slices(), 3) << m.name();
    int checked = 0;
    for (std::size_t i = 0; i < m.slice_count(); ++i) {
      const SliceInfo slice = m.slice_info(i);
      if (slice.theta == 0 || !(slice.integral > 0)) continue;
      const double axis = m.slice_info(0).phi;  // the first azimuth is the axis
      const double rel = double(slice.phi) - axis;
      for (const double phi : {axis + rel, axis + rel + kPi, axis - rel, axis - rel + kPi}) {
        const Vec3 wo{float(std::sin(slice.theta) * std::cos(phi)), float(std::sin(slice.theta) * std::sin(phi)), float(std::cos(slice.theta))};
        for (int n = 0; n < 50; ++n) {
          const BsdfSample s = m.sample(wo, float((n + 0.5) / 50), float(std::fmod(n * 0.618034, 1.0)));
          ASSERT_TRUE(s.ok());
          ASSERT_NEAR(luminance(s.weight), slice.integral, 2e-3 * slice.integral)
              << m.name() << " slice θ " << slice.theta << " φ " << slice.phi << " served at φ " << phi;
        }
        ++checked;
      }
    }
    EXPECT_EQ(checked, 4 * 5 * 3) << m.name();
  }
}

// The caller's generator gives 3T + 1 numbers to a sample of T trials, as runtime.h says (a
// renderer counting its dimensions relies on it): two for the first trial's leaf and point,
// then a height, the next trial's leaf number (drawn ahead, to prefetch) and, on a rejection,
// the next point. Over 4 000 samples of a glossy Ward, many of them retry.
TEST(Sampling, TheCallersGeneratorGivesThreeNumbersATrialAndOneMore) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json(
      {R"({"name": "w", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})"}, R"({"slices": 8})")));
  const Material& m = lib->material(0);
  struct Counting {
    detail::Pcg32 rng{5};
    int drawn = 0;
    double operator()() noexcept { return ++drawn, rng.next_double(); }
  } source;
  int retried = 0;
  for (int k = 0; k < 4000; ++k) {
    source.drawn = 0;
    const BsdfSample s = m.sample(incident(20 + k % 60, 7 * k), UniformSource(source));
    ASSERT_TRUE(s.ok());
    ASSERT_EQ(source.drawn, 3 * s.trials + 1) << "sample " << k;
    retried += s.trials > 1;
  }
  EXPECT_GT(retried, 1000);
}

}  // namespace
}  // namespace brdfbake::test
