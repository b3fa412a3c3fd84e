// Numerical stress: every model at typical and extreme parameters, at incident angles from
// normal to 89.9°. Every sample is finite, unit length and above the horizon, its pdf and
// weight finite and positive, pdf(wo, wi) agrees with it, and the samples pass a chi-square
// goodness-of-fit against pdf() (Šidák-corrected 1 % over the whole suite).
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/random.h"
#include "chi_square.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr double kThetas[] = {0, 30, 60, 80, 89, 89.9};
constexpr int kSamples = 50000, kExpensiveSamples = 20000;
constexpr double kAlpha = 0.01;

// Azimuths per angle: one for isotropic materials, and for anisotropic ones also an azimuth in
// the mirrored half of the symmetry cell.
std::vector<double> azimuths(const CatalogueEntry& c) { return c.anisotropic ? std::vector<double>{20, 123} : std::vector<double>{20}; }

std::vector<CatalogueEntry> all_entries() {
  std::vector<CatalogueEntry> out = analytic_catalogue();
  for (const auto& c : stress_catalogue()) out.push_back(c);
  return out;
}

int cases_in_suite() {
  int n = 0;
  for (const auto& c : all_entries()) n += int(std::size(kThetas) * azimuths(c).size());
  return n;
}

bool finite(const Rgb& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }
bool non_negative(const Rgb& c) { return c.r >= 0 && c.g >= 0 && c.b >= 0; }

class Stress : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(Stress, SamplesAreFiniteConsistentAndFollowThePdfFromNormalToGrazing) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({c.json}, R"({"slices": 30})")));
  const Material& m = lib->material(0);
  const int samples = c.expensive ? kExpensiveSamples : kSamples;
  detail::Pcg32 rng(0x57e55);
  for (const double theta : kThetas)
    for (const double phi : azimuths(c)) {
      const Vec3 wo = incident(theta, phi);
      const std::string what = c.name + " θ=" + std::to_string(theta) + " φ=" + std::to_string(phi);
      std::vector<Vec3> dirs;
      dirs.reserve(samples);
      for (int i = 0; i < samples; ++i) {
        const BsdfSample s = m.sample(wo, UniformSource(rng));
        ASSERT_TRUE(s.ok()) << what << ": status " << int(s.status);
        const double len = std::sqrt(double(s.wi.x) * s.wi.x + double(s.wi.y) * s.wi.y + double(s.wi.z) * s.wi.z);
        ASSERT_TRUE(std::isfinite(len) && std::fabs(len - 1) < 1e-5 && s.wi.z > 0) << what << ": wi not a unit direction above the surface";
        ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0) << what << ": pdf " << s.pdf;
        ASSERT_TRUE(finite(s.weight) && non_negative(s.weight) && finite(s.f) && non_negative(s.f)) << what << ": weight or f";
        if (i % 16 == 0) {
          const float pdf = m.pdf(wo, s.wi);
          ASSERT_NEAR(s.pdf, pdf, 2e-4 * pdf) << what;
        }
        dirs.push_back(s.wi);
      }
      const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(m.pdf(wo, wi)); });
      EXPECT_NEAR(r.pdf_integral, 1.0, 3e-3) << what << ": " << r.detail;
      EXPECT_EQ(r.outside, 0u) << what << ": " << r.detail;
      EXPECT_GE(r.p_value, sidak(kAlpha, cases_in_suite())) << what << ": " << r.detail;
    }
}

INSTANTIATE_TEST_SUITE_P(AllModels, Stress, ::testing::ValuesIn(all_entries()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace brdfbake::test
