// Chi-square goodness-of-fit for every model: the samples of sample(wo, u), sample(wo, generator)
// and sample_batch must follow pdf(wo, ·), at normal incidence, at a slice angle, between two
// slices (serving wo by the nearest slice and by the blend of its neighbours) and at grazing
// incidence; and so must the one-evaluation sampler's (SliceSampler::one_evaluation). 500 000
// samples a case (40 000 for the two models that cost a microsecond per evaluation);
// Šidák-corrected 1 % over all cases.
#include <gtest/gtest.h>

#include <tuple>

#include "brdfbake/random.h"
#include "chi_square.h"
#include "model/bake_model.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr int kSamples = 500000, kExpensiveSamples = 40000;
constexpr double kAlpha = 0.01;
constexpr int kEntryPoints = 3;
constexpr int kCrestSlices = 3;  // CrestChiSquare: normal, middle and grazing slice directions
constexpr int kOneEvaluationEntries = 2;  // OneEvaluationChiSquare: sample(wo, u) and the batch

// The crest catalogue without its Poulin–Fournier streak: n 10⁶ costs microseconds an
// evaluation, and the cells along a crest take millions of pdf() calls (minutes; its bounds
// are tested in Crests/Bounds, its albedo against the thorough rule).
std::vector<CatalogueEntry> cheap_crests() {
  std::vector<CatalogueEntry> out;
  for (const CatalogueEntry& c : crest_catalogue())
    if (!c.expensive) out.push_back(c);
  return out;
}

// Every catalogue material × its directions × the entry points, plus the power check.
int cases_in_suite() {
  int n = 0;
  for (const CatalogueEntry& c : analytic_catalogue())
    n += (c.anisotropic ? 7 : 5) * kEntryPoints + (c.anisotropic ? 5 : 4) * kOneEvaluationEntries;
  n += static_cast<int>(cheap_crests().size()) * kCrestSlices;
  return n + 1;  // the power check
}

enum class Entry { fixed_dimension, generator, batch };

std::vector<Vec3> draw(const Material& m, const Vec3& wo, Entry entry, std::uint64_t seed, int samples) {
  std::vector<Vec3> out;
  out.reserve(samples);
  detail::Pcg32 rng(seed);
  if (entry == Entry::batch) {
    std::vector<BsdfSample> batch(5000);
    for (int done = 0; done < samples; done += int(batch.size())) {
      EXPECT_EQ(m.sample_batch(wo, rng.next_u32(), batch.data(), batch.size()), batch.size());
      for (const auto& s : batch)
        if (s.ok()) out.push_back(s.wi);
    }
    return out;
  }
  for (int i = 0; i < samples; ++i) {
    const BsdfSample s = entry == Entry::generator ? m.sample(wo, UniformSource(rng))
                                                   : m.sample(wo, float(rng.next_double()), float(rng.next_double()));
    if (s.ok()) out.push_back(s.wi);
  }
  return out;
}

// `integral_tolerance`: how far the helper's integral of the pdf over its cells may be from 1.
// Its adaptive Simpson rule is good to 2e-3 for the rejection sampler's smooth pdfs; the
// one-evaluation pdf jumps at every leaf edge, which it resolves less well; a midpoint sum over
// the disk checks that integral instead (OneEvaluationSampler.TheDensityIntegratesToOne).
void expect_fits(const Material& m, const Vec3& wo, Entry entry, int samples, const std::string& what,
                 double integral_tolerance = 2e-3) {
  const std::vector<Vec3> dirs = draw(m, wo, entry, 0x5eed + int(entry), samples);
  ASSERT_EQ(dirs.size(), std::size_t(samples)) << what << ": some samples failed";
  const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(m.pdf(wo, wi)); });
  EXPECT_NEAR(r.pdf_integral, 1.0, integral_tolerance) << what << ": " << r.detail;
  EXPECT_EQ(r.outside, 0u) << what << ": " << r.detail;
  EXPECT_GE(r.p_value, sidak(kAlpha, cases_in_suite())) << what << ": " << r.detail;
}

class ChiSquare : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(ChiSquare, SamplesFollowThePdfAtEveryKindOfIncidentAngle) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  const std::string path = bake_json(dir, library_json({c.json}));
  const auto nearest = open_library(path, SliceChoice::nearest), blend = open_library(path, SliceChoice::blend);
  ASSERT_NE(nearest->find(c.name), nullptr);
  // 90 slices: θ_k = k° (30 slices: 3k°). 30° is a slice, 30.5° is between two, 87° is grazing.
  // The slice choice only matters between slices: there both are tested.
  struct Case {
    double theta, phi;
    SliceChoice choice;
  };
  std::vector<Case> cases = {{0, 0, SliceChoice::nearest},
                             {30, 0, SliceChoice::nearest},
                             {30.5, 10, SliceChoice::nearest},
                             {30.5, 10, SliceChoice::blend},
                             {87, 200, SliceChoice::nearest}};
  if (c.anisotropic)  // between two azimuth slices as well
    cases.insert(cases.end(), {{60, 37, SliceChoice::nearest}, {60, 37, SliceChoice::blend}});
  for (const Case& k : cases)
    for (Entry e : {Entry::fixed_dimension, Entry::generator, Entry::batch}) {
      const std::string what = c.name + " θ=" + std::to_string(k.theta) + " φ=" + std::to_string(k.phi) +
                               (k.choice == SliceChoice::blend ? " blend" : " nearest") + " entry " + std::to_string(int(e));
      const Material& m = *(k.choice == SliceChoice::blend ? blend : nearest)->find(c.name);
      expect_fits(m, incident(k.theta, k.phi), e, c.expensive ? kExpensiveSamples : kSamples, what);
    }
}

INSTANTIATE_TEST_SUITE_P(AllModels, ChiSquare, ::testing::ValuesIn(analytic_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });

// Crests thinner than the bake's grids (crest_catalogue): the samples of sample(wo, u) at three
// of a material's slice directions, where the pdf's crests lie where wo's own do,
// wi·a = −wo·a for each crest axis a, which the harness integrates along (chi_square's crests):
// its fixed rules step over a crest 0.1° wide.
// The one-evaluation sampler's samples follow its (piecewise-constant) pdf: at normal
// incidence, between two slices by either choice, at grazing incidence, and between two azimuth
// slices by the blend.
class OneEvaluationChiSquare : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(OneEvaluationChiSquare, SamplesFollowThePdfAtEveryKindOfIncidentAngle) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  const std::string path = bake_json(dir, library_json({c.json}));
  const auto nearest = open_library(path, SliceChoice::nearest, SliceSampler::one_evaluation);
  const auto blend = open_library(path, SliceChoice::blend, SliceSampler::one_evaluation);
  ASSERT_EQ(nearest->find(c.name)->sampler(), SliceSampler::one_evaluation);
  std::vector<std::tuple<double, double, const Library*>> cases = {
      {0, 0, nearest.get()}, {30.5, 10, nearest.get()}, {30.5, 10, blend.get()}, {87, 200, nearest.get()}};
  if (c.anisotropic) cases.emplace_back(60, 37, blend.get());
  for (const auto& [theta, phi, lib] : cases)
    for (Entry e : {Entry::fixed_dimension, Entry::batch}) {
      const std::string what = c.name + " one evaluation θ=" + std::to_string(theta) + " φ=" + std::to_string(phi) +
                               (lib == blend.get() ? " blend" : " nearest") + " entry " + std::to_string(int(e));
      expect_fits(*lib->find(c.name), incident(theta, phi), e, c.expensive ? kExpensiveSamples : kSamples, what, 1e-2);
    }
}

INSTANTIATE_TEST_SUITE_P(AllModels, OneEvaluationChiSquare, ::testing::ValuesIn(analytic_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });

class CrestChiSquare : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(CrestChiSquare, SamplesFollowThePdfAlongItsCrests) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  const auto lib = open_library(bake_json(dir, library_json({c.json})));
  const Material& m = *lib->find(c.name);
  double axes[compiler::kMaxCrestAxes][2];
  const int count = compiler::crest_axes(m.brdf(), axes);
  ASSERT_GT(count, 0) << c.name;
  const int nt = m.theta_slices(), np = m.phi_slices();
  const int slices[kCrestSlices] = {0 * np + np / 2, (nt / 3) * np + np - 1, (nt - 2) * np + np / 3};
  for (const int i : slices) {
    const SliceInfo s = m.slice_info(std::size_t(i));
    const double st = std::sin(double(s.theta));
    const Vec3 wo{float(st * std::cos(double(s.phi))), float(st * std::sin(double(s.phi))), float(std::cos(double(s.theta)))};
    std::vector<Crest> crests;
    for (int k = 0; k < count; ++k) crests.push_back(Crest{axes[k][0], axes[k][1], -(wo.x * axes[k][0] + wo.y * axes[k][1])});
    const std::string what = c.name + " slice " + std::to_string(i) + " θ=" + std::to_string(s.theta) + " φ=" + std::to_string(s.phi);
    const std::vector<Vec3> dirs = draw(m, wo, Entry::fixed_dimension, 0xc4e57 + i, kSamples);
    ASSERT_EQ(dirs.size(), std::size_t(kSamples)) << what << ": some samples failed";
    const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(m.pdf(wo, wi)); }, crests);
    EXPECT_NEAR(r.pdf_integral, 1.0, 1e-4) << what << ": " << r.detail;  // the crest's mass integrated too
    EXPECT_EQ(r.outside, 0u) << what << ": " << r.detail;
    EXPECT_GE(r.p_value, sidak(kAlpha, cases_in_suite())) << what << ": " << r.detail;
  }
}

INSTANTIATE_TEST_SUITE_P(Crests, CrestChiSquare, ::testing::ValuesIn(cheap_crests()),
                         [](const auto& param_info) { return param_info.param.name; });

// The test has power: samples of Blinn n = 100 are rejected against the pdf of n = 80.
TEST(ChiSquarePower, RejectsASlightlyWrongDistribution) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({
      R"({"name": "a", "model": "blinn", "params": {"kd": 0.3, "ks": 0.7, "n": 100}})",
      R"({"name": "b", "model": "blinn", "params": {"kd": 0.3, "ks": 0.7, "n": 80}})"})));
  const Vec3 wo = incident(40);
  const std::vector<Vec3> dirs = draw(*lib->find("a"), wo, Entry::generator, 7, kSamples);
  const Material& b = *lib->find("b");
  const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(b.pdf(wo, wi)); });
  EXPECT_LT(r.p_value, 1e-6) << r.detail;
}

TEST(ChiSquareMath, UpperTailMatchesKnownValues) {
  // chi-square quantiles: P(X > 6.635) = 0.01 for 1 dof, P(X > 135.807) = 0.01 for 100 dof.
  EXPECT_NEAR(chi_square_upper_tail(6.6349, 1), 0.01, 1e-4);
  EXPECT_NEAR(chi_square_upper_tail(135.807, 100), 0.01, 1e-4);
  EXPECT_NEAR(chi_square_upper_tail(2.0, 2), std::exp(-1.0), 1e-9);
}

}  // namespace
}  // namespace brdfbake::test
