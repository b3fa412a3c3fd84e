// The albedo of a measured table is the integral of the very lookup the runtime samples: exact
// at normal incidence, where it reduces to a sum over elevation, and within 1e-4 of stratified
// references elsewhere, for tables with sharp peaks, sheen, retro-reflection and missing
// entries, at every elevation the bake uses including 0° and the last slice.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "albedo/measured_albedo.h"
#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/slice_incident.h"
#include "brdfbake/models.h"
#include "brdfbake/random.h"
#include "synthetic_library.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// A synthetic table (tools/synthetic_library.h) written in the MERL layout and read back as a
// bake reads it.
struct Table {
  std::string name;
  std::vector<float> rgb;
  models::Merl merl() const { return models::Merl{rgb.data()}; }
};
Table read_table(const TempDir& dir, const std::string& kind, bool phi_d_noise) {
  compiler::write_merl_file(dir.path(kind + ".binary"), tools::synthetic_merl_table(kind, phi_d_noise));
  return {kind, compiler::read_merl_file(dir.path(kind + ".binary"), kind)};
}
double theta_h_of(int ih) { return double(ih) * ih / (90.0 * 90.0) * kPi / 2; }
double theta_d_of(int id) { return id * kPi / 180; }

// A sharp glossy peak, grazing sheen with a φd ridge, retro-reflection, and a table with holes.
std::vector<Table> tables(bool phi_d_noise = true) {
  TempDir dir;
  std::vector<Table> t;
  for (const char* kind : {"glossy", "sheen", "retro", "holes"}) t.push_back(read_table(dir, kind, phi_d_noise));
  return t;
}

// At wo = n: θh = θd = θi / 2 and the lookup depends on θi alone, constant between the θi where
// θh or θd crosses an edge, so ∫ f cos θi dωi = π Σ f (sin² b − sin² a) over those pieces.
double normal_incidence_albedo(const models::Merl& table) {
  std::vector<double> cuts = {0.0, kPi / 2};
  for (int j = 1; j < 90; ++j) cuts.insert(cuts.end(), {2 * theta_h_of(j), 2 * theta_d_of(j)});
  std::sort(cuts.begin(), cuts.end());
  double total = 0;
  for (std::size_t i = 1; i < cuts.size(); ++i) {
    const double a = cuts[i - 1], b = std::min(cuts[i], kPi / 2), half = 0.25 * (a + b);
    if (!(b > a)) continue;
    const int ih = std::clamp(int(std::sqrt(half / (kPi / 2)) * 90), 0, 89), id = std::clamp(int(half / (kPi / 2) * 90), 0, 89);
    total += table.luminance_at(models::merl_offset(ih, id, 0)) * kPi * (std::pow(std::sin(b), 2) - std::pow(std::sin(a), 2));
  }
  return total;
}

// A stratified reference over the half vector: every θh bin in `rows` strata, the azimuth in
// `columns`, one jittered point each, looked up as the runtime looks up (BrdfModel's merl).
double stratified_albedo(const models::Merl& table, const Dir& wo, int rows, int columns) {
  BrdfModel brdf;
  EXPECT_TRUE(BrdfModel::from_coefficients(ModelId::merl, nullptr, 0, table.rgb, &brdf));
  detail::Pcg32 rng(19);
  double total = 0;
  for (int ih = 0; ih < 90; ++ih) {
    const double lo = theta_h_of(ih), step = (theta_h_of(ih + 1) - lo) / rows;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const double theta_h = lo + (r + rng.next_double()) * step, phi = -kPi + (c + rng.next_double()) * 2 * kPi / columns;
        total += half_vector_integrand(brdf, wo, theta_h, phi) * std::sin(theta_h) * step;
      }
  }
  return total * 2 * kPi / columns;
}

TEST(MeasuredAlbedo, AtNormalIncidenceIsTheExactSumOverElevation) {
  for (const Table& t : tables(false)) {
    std::uint64_t evaluations = 0;
    const double exact = normal_incidence_albedo(t.merl());
    EXPECT_NEAR(compiler::measured_albedo(t.merl(), Dir{0, 0, 1}, &evaluations), exact, 1e-7 * exact) << t.name;
    EXPECT_GT(evaluations, 0u);
  }
}

// The target is 1e-4. With 32 × 4096 points a θh bin the references are good to ~1e-5 (two
// resolutions' spread, docs/accuracy.md); each table at two elevations, between them every
// kind of slice: next to normal incidence, middle, and the last slice (89° of 90).
TEST(MeasuredAlbedo, MatchesAStratifiedReferenceAtEveryElevation) {
  const std::vector<Table> all = tables();
  const std::pair<int, double> cases[] = {{0, 0.5}, {0, 61.0}, {1, 7.0}, {1, 89.0}, {2, 33.0}, {2, 89.0}, {3, 0.5}, {3, 61.0}};
  for (const auto& [table, theta] : cases) {
    const Table& t = all[table];
    const Dir wo{std::sin(theta * kPi / 180), 0, std::cos(theta * kPi / 180)};
    std::uint64_t evaluations = 0;
    const double reference = stratified_albedo(t.merl(), wo, 32, 4096);
    EXPECT_NEAR(compiler::measured_albedo(t.merl(), wo, &evaluations), reference, 1e-4 * reference) << t.name << " at " << theta << "°";
  }
}

// The bake stores that integral: a material on the holed table, exact at its 0° slice, the
// others what measured_albedo gives for their wo.
TEST(MeasuredAlbedo, EveryBakedSliceStoresIt) {
  TempDir dir;
  compiler::write_merl_file(dir.path("m.binary"), tools::synthetic_merl_table("holes", false));
  const std::vector<float> read = compiler::read_merl_file(dir.path("m.binary"), "test");
  const models::Merl table{read.data()};
  auto lib = open_library(bake_json(dir, library_json({R"({"name": "m", "model": "merl", "file": "m.binary"})"}, R"({"slices": 4})")));
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(lib->find("m")->section_data());
  ASSERT_EQ(data->slices()->size(), 4u);
  const double exact = normal_incidence_albedo(table);
  EXPECT_NEAR(data->slices()->Get(0)->integral(), exact, 1e-7 * exact);
  for (unsigned i = 1; i < 4; ++i) {
    const fb::Slice* s = data->slices()->Get(i);
    std::uint64_t evaluations = 0;
    EXPECT_DOUBLE_EQ(s->integral(), compiler::measured_albedo(table, fb::slice_incident(s->theta(), 0).wo, &evaluations)) << "slice " << i;
  }
}

}  // namespace
}  // namespace brdfbake::test
