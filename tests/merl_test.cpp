// MERL: a table written in the real binary layout reads back with the reference indexing, and
// a measured material bakes and samples exactly (chi-square).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/random.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// A plausible measured material: diffuse plus a θh lobe, channels differing, bin noise, and
// unmeasured (negative) entries at θd > 86°.
std::vector<double> synthetic_table() {
  const std::size_t n = models::kMerlChannelSize;
  std::vector<double> t(3 * n);
  detail::Pcg32 rng(11);
  for (int ih = 0; ih < 90; ++ih)
    for (int id = 0; id < 90; ++id)
      for (int ip = 0; ip < 180; ++ip) {
        const double th = std::pow(ih / 90.0, 2) * kPi / 2, td = id / 90.0 * kPi / 2;
        const std::size_t i = ip + id * 180 + std::size_t(ih) * 180 * 90;
        for (int c = 0; c < 3; ++c) {
          const double v = (0.2 + 0.1 * c) / kPi + 2.0 * std::exp(-th * th / 0.02) * (1 + 0.5 * td);
          t[c * n + i] = id > 86 ? -1.0 : v * (0.97 + 0.06 * rng.next_double()) / models::kMerlScale[c];
        }
      }
  return t;
}

TEST(Merl, ReadsTheBinaryLayoutWithTheReferenceIndexing) {
  TempDir dir;
  const std::vector<double> table = synthetic_table();
  compiler::write_merl_file(dir.path("m.binary"), table);
  const std::vector<float> rgb = compiler::read_merl_file(dir.path("m.binary"), "test");
  ASSERT_EQ(rgb.size(), 3 * models::kMerlChannelSize);
  models::Merl m{rgb.data()};
  // At the mirror direction θh = 0 → bin 0; θd = θ → bin int(θ/(π/2)·90); φd folded.
  const double t = 0.5;
  const Dir wi{std::sin(t), 0, std::cos(t)}, wo{-std::sin(t), 0, std::cos(t)};
  const std::size_t id = std::size_t(t / (kPi / 2) * 90);
  const std::size_t expected = models::merl_index(wi, wo);
  EXPECT_EQ(expected / (180 * 90), 0u);
  EXPECT_EQ((expected / 180) % 90, id);
  EXPECT_NEAR(m.eval_rgb(wi, wo).g, table[models::kMerlChannelSize + expected] * models::kMerlScale[1], 1e-6);
  // Reciprocity of the index away from the φd = 0 / π fold, and unmeasured entries read as zero.
  const Dir wo2{std::sin(0.9) * std::cos(2.5), std::sin(0.9) * std::sin(2.5), std::cos(0.9)};
  EXPECT_EQ(models::merl_index(wi, wo2), models::merl_index(wo2, wi));
  const Dir grazing_i{std::sin(1.56), 0.0, std::cos(1.56)}, grazing_o{std::sin(1.56) * std::cos(3.0), std::sin(1.56) * std::sin(3.0), std::cos(1.56)};
  const std::size_t g = models::merl_index(grazing_i, grazing_o);
  if ((g / 180) % 90 > 86) {
    EXPECT_EQ(m.eval_rgb(grazing_i, grazing_o).r, 0.0f);
  }
}

// At normal incidence every pair lies on the φd fold (0 ≡ π), where the reader's rounding
// picked bin 0 or 179 pair by pair; the lookup reads bin 0 there, the bin the albedo integrates.
TEST(Merl, ASliceAtNormalIncidenceReadsOnePhiDBin) {
  detail::Pcg32 rng(23);
  const Dir n{0, 0, 1};
  for (int i = 0; i < 20000; ++i) {
    const Dir wi = random_upper_direction(rng, 0.0);
    ASSERT_EQ(models::merl_bin(wi, n).phi_d, 0) << wi.x << " " << wi.y << " " << wi.z;
  }
}

// The table the runtime evaluates is the file's, bit for bit, after the compressed table's
// round trip (the writer puts it in byte planes before zstd, the runtime back as it inflates).
TEST(Merl, TheBakedTableIsTheFilesTableBitForBit) {
  TempDir dir;
  compiler::write_merl_file(dir.path("m.binary"), synthetic_table());
  const std::string baked = bake_json(dir, library_json({R"({"name": "m", "model": "merl", "file": "m.binary"})"}, R"({"slices": 4})"));
  const std::vector<float> rgb = compiler::read_merl_file(dir.path("m.binary"), "test");
  EXPECT_LT(std::filesystem::file_size(baked), rgb.size() * sizeof(float)) << "the table is compressed";
  auto lib = open_library(baked);
  const models::Merl table = measured_table_of(*lib->find("m"));
  ASSERT_NE(table.rgb, nullptr);
  EXPECT_EQ(std::memcmp(table.rgb, rgb.data(), rgb.size() * sizeof(float)), 0);
}

// A bake that let the tables go after checking them (as `brdfbake bake` does) reads each again
// when it bakes its material and writes the same bytes; a table changed in between is refused,
// naming the material and the file, and no output is written.
TEST(Merl, ABakeReadsEachTableAgainAndRefusesOneThatChanged) {
  TempDir dir;
  compiler::write_merl_file(dir.path("m.binary"), synthetic_table());
  write_text(dir.path("lib.json"), library_json({R"({"name": "m", "model": "merl", "file": "m.binary"})",
                                                 R"({"name": "n", "model": "merl", "file": "m.binary"})"}, R"({"slices": 3})"));
  const auto loaded = compiler::load_material_library(dir.path("lib.json"), {});
  const auto checked = compiler::load_material_library(dir.path("lib.json"), {}, compiler::MeasuredTables::checked);
  ASSERT_EQ(checked.size(), 2u);
  EXPECT_TRUE(checked[0].measured_rgb.empty());
  EXPECT_EQ(checked[0].measured_digest, loaded[0].measured_digest);
  compiler::bake_library(loaded, dir.path("loaded.bb"), {});
  compiler::bake_library(checked, dir.path("checked.bb"), {});
  EXPECT_EQ(read_bytes(dir.path("checked.bb")), read_bytes(dir.path("loaded.bb")));

  std::vector<double> changed = synthetic_table();
  changed[12345] *= 1.5;
  compiler::write_merl_file(dir.path("m.binary"), changed);
  try {
    compiler::bake_library(checked, dir.path("stale.bb"), {});
    ADD_FAILURE() << "a table changed since the library was read was baked";
  } catch (const compiler::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'m'"), std::string::npos) << what;
    EXPECT_NE(what.find("m.binary changed after the library was read"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path("stale.bb")));
}

TEST(Merl, MeasuredMaterialSamplesItsPdf) {
  TempDir dir;
  compiler::write_merl_file(dir.path("m.binary"), synthetic_table());
  auto lib = open_library(bake_json(dir, library_json({R"({"name": "m", "model": "merl", "file": "m.binary"})"}, R"({"slices": 30})")));
  const Material& m = *lib->find("m");
  EXPECT_EQ(m.model(), ModelId::merl);
  expect_samples_follow_pdf(m, {0.0, 30.0, 40.5, 86.0}, 15, 300000);
}

}  // namespace
}  // namespace brdfbake::test
