// Measured tables in half precision (measured_precision half): the conversions are exact where
// they must be and round to the nearest half, a half table is the float table rounded (each
// value within 2^-11 relative, or 2^-25 absolute below the normal halves) and the bake samples
// that rounded lookup exactly, the setting is checked and keys the bake, and a damaged half is
// refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/models/merl.h"
#include "output/baked_file_writer.h"
#include "synthetic_library.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr std::size_t kValues = 3 * models::kMerlChannelSize;

TEST(HalfPrecision, EveryFiniteHalfRoundTripsAndFloatsRoundToTheNearest) {
  for (std::uint32_t h = 0; h < 0x7bffu; ++h) {
    const float a = models::half_to_float(std::uint16_t(h)), b = models::half_to_float(std::uint16_t(h + 1));
    ASSERT_LT(a, b) << h;
    ASSERT_EQ(compiler::float_to_half(a), h);
    const float mid = a + (b - a) / 2;  // exact in float: halves have 11 significant bits
    ASSERT_EQ(compiler::float_to_half(mid), (h & 1u) ? h + 1 : h) << "ties go to the even half, " << h;
    ASSERT_EQ(compiler::float_to_half(std::nextafter(mid, 0.0f)), h) << h;
    ASSERT_EQ(compiler::float_to_half(std::nextafter(mid, 1e9f)), h + 1) << h;
  }
  EXPECT_EQ(models::half_to_float(0x3c00u), 1.0f);
  EXPECT_EQ(models::half_to_float(0x7bffu), 65504.0f);
  EXPECT_EQ(models::half_to_float(0x0001u), 0x1p-24f);
  EXPECT_EQ(compiler::float_to_half(65504.0f), 0x7bffu);
  EXPECT_EQ(compiler::float_to_half(65505.0f), 0x7c00u) << "above the largest half: refused, not rounded down";
  EXPECT_EQ(compiler::float_to_half(0x1p-26f), 0u);
}

// The glossy synthetic table (a θh peak 0.6° wide, bin noise) baked in both precisions.
struct TwoBakes {
  TempDir dir;
  std::unique_ptr<Library> single, half;
  TwoBakes() {
    tools::write_synthetic_merl_file(dir.path("g.binary"), "glossy");
    const std::string entry = R"({"name": "g", "model": "merl", "file": "g.binary"})";
    write_text(dir.path("float.json"), library_json({entry}, R"({"slices": 6})"));
    write_text(dir.path("half.json"), library_json({entry}, R"({"slices": 6, "measured_precision": "half"})"));
    compiler::bake_library(compiler::load_material_library(dir.path("float.json"), {}), dir.path("float.bb"), {});
    compiler::bake_library(compiler::load_material_library(dir.path("half.json"), {}), dir.path("half.bb"), {});
    single = open_library(dir.path("float.bb"));
    half = open_library(dir.path("half.bb"));
  }
};

TEST(HalfPrecision, AHalfTableIsTheFloatTableRoundedAndTheBakeSamplesItExactly) {
  TwoBakes t;
  const Material& f = t.single->material(0);
  const Material& h = t.half->material(0);
  const models::Merl tf = measured_table_of(f), th = measured_table_of(h);
  ASSERT_NE(tf.rgb, nullptr);
  ASSERT_EQ(th.rgb, nullptr);
  ASSERT_NE(th.rgb_half, nullptr);
  double worst = 0;
  for (std::size_t i = 0; i < kValues; ++i) {
    const double v = tf.rgb[i], r = models::half_to_float(th.rgb_half[i]);
    ASSERT_LE(std::fabs(r - v), std::max(v * 0x1p-11, 0x1p-25)) << "entry " << i;
    if (v >= 0x1p-14) worst = std::max(worst, std::fabs(r - v) / v);
  }
  EXPECT_GT(worst, 0.0) << "the glossy table's noise is not exact in half precision";
  // The albedo is the rounded table's (it moves, so the bake integrated what the file holds),
  // and moves by the rounding at most.
  for (std::size_t s = 0; s < f.slice_count(); ++s) {
    EXPECT_NE(h.slice_info(s).integral, f.slice_info(s).integral) << "slice " << s;
    EXPECT_NEAR(h.slice_info(s).integral / f.slice_info(s).integral, 1.0, 0x1p-11) << "slice " << s;
  }
  expect_samples_follow_pdf(h, {0.0, 40.0}, 15, 300000);
}

TEST(HalfPrecision, TheSettingIsCheckedAndKeysTheBake) {
  TempDir dir;
  tools::write_synthetic_merl_file(dir.path("g.binary"), "smooth");
  const std::string entry = R"({"name": "g", "model": "merl", "file": "g.binary"})";
  auto error_of = [&](const std::string& json) {
    write_text(dir.path("bad.json"), json);
    try {
      compiler::load_material_library(dir.path("bad.json"), {});
    } catch (const compiler::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(library_json({entry}, R"({"measured_precision": "double"})")).find("'measured_precision' = 'double' is not one of: float, half"),
            std::string::npos);
  EXPECT_NE(error_of(library_json({R"({"name": "c", "model": "lambert", "measured_precision": "half"})"})).find("only for merl materials"),
            std::string::npos);
  // A value beyond the largest half is named, not clamped.
  std::vector<double> huge = tools::synthetic_merl_table("smooth");
  huge[4321] = 1e8;
  compiler::write_merl_file(dir.path("huge.binary"), huge);
  const std::string message = error_of(library_json({R"({"name": "h", "model": "merl", "file": "huge.binary", "measured_precision": "half"})"}));
  EXPECT_NE(message.find("above 65504 at entry 4321"), std::string::npos) << message;
  EXPECT_NE(message.find("huge.binary"), std::string::npos) << message;
  // The command line's flag, and a float bake over it rebuilds the material.
  write_text(dir.path("lib.json"), library_json({entry}, R"({"slices": 3})"));
  const std::string out = dir.path("out.bb");
  CliRun r = brdfbake(dir, "bake " + dir.path("lib.json") + " -o " + out + " --measured-precision half");
  ASSERT_EQ(r.status, 0) << r.err;
  {
    auto lib = open_library(out);
    EXPECT_NE(measured_table_of(lib->material(0)).rgb_half, nullptr);
  }
  r = brdfbake(dir, "bake " + dir.path("lib.json") + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(r.out).back(), "rebuilt 1, reused 0, removed 0");
  auto lib = open_library(out);
  EXPECT_EQ(measured_table_of(lib->material(0)).rgb_half, nullptr);
  EXPECT_NE(measured_table_of(lib->material(0)).rgb, nullptr);
}

TEST(HalfPrecision, ADamagedHalfIsRefusedByItsIndex) {
  TempDir dir;
  tools::write_synthetic_merl_file(dir.path("g.binary"), "smooth");
  auto lib = open_library(bake_json(dir, library_json({R"({"name": "g", "model": "merl", "file": "g.binary"})"},
                                                      R"({"slices": 2, "measured_precision": "half"})")));
  const Material& m = lib->material(0);
  const models::Merl table = measured_table_of(m);
  for (const std::uint16_t bad : {std::uint16_t(0x7e00u), std::uint16_t(0x7c00u), std::uint16_t(0xbc00u)}) {
    compiler::MaterialSection s;  // the material as it is, its table stored raw with one value damaged
    s.name = std::string(m.name());
    s.model = m.model();
    s.content_hash = m.content_hash();
    s.raw_size = m.section_size();
    s.bytes.assign(m.section_data(), m.section_data() + m.section_size());
    compiler::TableSection t;
    t.key.half = true;
    s.table = t.key;
    t.raw_size = kValues * 2;
    t.bytes.assign(reinterpret_cast<const std::uint8_t*>(table.rgb_half), reinterpret_cast<const std::uint8_t*>(table.rgb_half + kValues));
    std::memcpy(&t.bytes[7 * 2], &bad, 2);
    compiler::write_library_file(dir.path("bad.bb"), {std::move(s)}, {std::move(t)});
    Library l;
    std::string error;
    EXPECT_FALSE(l.open(dir.path("bad.bb"), &error));
    EXPECT_NE(error.find("'g': measured table 0: has a negative or non-finite value at index 7"), std::string::npos) << error;
    EXPECT_NE(error.find("bad.bb"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace brdfbake::test
