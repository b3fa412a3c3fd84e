// Measured tables shared: a file holds each table once however many materials name it (by its
// values and precision), the runtime loads it once for all of them, and an incremental bake, a
// merge of shards and a damaged table keep that true or say what is wrong.
#include <gtest/gtest.h>

#include <zstd.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/table_planes.h"
#include "output/baked_file_reader.h"
#include "output/baked_file_writer.h"
#include "synthetic_library.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr std::size_t kValues = 3 * models::kMerlChannelSize;

// Two tables and five materials: three on a.binary (one of them in half precision), one on
// b.binary, one analytic.
struct SharedLibrary {
  TempDir dir;
  std::vector<compiler::MaterialSpec> specs;
  SharedLibrary() {
    tools::write_synthetic_merl_file(dir.path("a.binary"), "glossy");
    tools::write_synthetic_merl_file(dir.path("b.binary"), "smooth");
    write_text(dir.path("lib.json"), library_json({R"({"name": "a1", "model": "merl", "file": "a.binary"})",
                                                   R"({"name": "a2", "model": "merl", "file": "a.binary", "max_depth": 4})",
                                                   R"({"name": "a-half", "model": "merl", "file": "a.binary", "measured_precision": "half"})",
                                                   R"({"name": "b", "model": "merl", "file": "b.binary"})",
                                                   R"({"name": "chalk", "model": "lambert"})"},
                                                  R"({"slices": 2})"));
    specs = compiler::load_material_library(dir.path("lib.json"), {}, compiler::MeasuredTables::checked);
  }
  std::string bake(const std::string& name, const std::vector<std::string>& only = {}, const std::vector<std::string>& reuse = {}) {
    compiler::BakeOptions options;
    options.reuse_from = reuse;
    const auto chosen = only.empty() ? specs : compiler::select_materials(specs, only, "test");
    compiler::bake(chosen, dir.path(name), options);
    return dir.path(name);
  }
};

TEST(SharedTable, MaterialsNamingOneTableShareItInTheFileAndInMemory) {
  SharedLibrary t;
  const std::string path = t.bake("all.bb");
  const compiler::StoredLibrary stored = compiler::read_baked_file(path);
  ASSERT_EQ(stored.tables.size(), 3u) << "a as float, a as half, b";
  ASSERT_EQ(stored.sections.size(), 5u);
  auto table_of = [&](const std::string& name) {
    for (const auto& s : stored.sections)
      if (s.name == name) return s.table;
    return std::optional<compiler::TableKey>();
  };
  EXPECT_EQ(*table_of("a1"), *table_of("a2"));
  EXPECT_EQ(table_of("a-half")->digest, t.specs[2].measured_digest);
  EXPECT_TRUE(table_of("a-half")->half);
  EXPECT_FALSE(table_of("a1") == table_of("b"));
  EXPECT_FALSE(table_of("chalk").has_value());
  // Tables in the order the materials, by name, first name them: a-half, a1, b.
  EXPECT_EQ(stored.tables[0].key, *table_of("a-half"));
  EXPECT_EQ(stored.tables[1].key, *table_of("a1"));
  EXPECT_EQ(stored.tables[2].key, *table_of("b"));

  for (const bool lazy : {false, true}) {
    Library lib;
    std::string error;
    OpenOptions options;
    options.lazy = lazy;
    ASSERT_TRUE(lib.open(path, &error, options)) << error;
    const Material* a2 = lib.find("a2");  // the second to name table a, looked up first
    const Material* a1 = lib.find("a1");
    ASSERT_NE(a1, nullptr);
    ASSERT_NE(a2, nullptr);
    EXPECT_NE(measured_table_of(*a1).rgb, nullptr);
    EXPECT_EQ(measured_table_of(*a1).rgb, measured_table_of(*a2).rgb) << "one table in memory, lazy " << lazy;
    EXPECT_NE(measured_table_of(*lib.find("b")).rgb, measured_table_of(*a1).rgb);
    EXPECT_NE(measured_table_of(*lib.find("a-half")).rgb_half, nullptr);
    EXPECT_EQ(measured_table_of(*lib.find("chalk")).rgb, nullptr);
  }
  // Opening one material of a table loads that table; the material samples as in the whole file.
  Library one;
  std::string error;
  OpenOptions only_a2;
  only_a2.materials = {"a2"};
  ASSERT_TRUE(one.open(path, &error, only_a2)) << error;
  ASSERT_EQ(one.size(), 1u);
  expect_samples_follow_pdf(one.material(0), {0.0}, 0, 100000);
}

// Shards each carry the tables their materials name; merged, each table is kept once and the
// file is the full bake's, byte for byte. A reused material whose table no material baked now
// names brings it from the file it came from.
TEST(SharedTable, MergesAndIncrementalBakesKeepEachTableOnceAndTheBytesOfAFullBake) {
  SharedLibrary t;
  const std::vector<std::string> names = {"a1", "a2", "b", "chalk"};
  const std::string full = t.bake("full.bb", names);
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    compiler::bake(compiler::shard_of(compiler::select_materials(t.specs, names, "test"), i, 2), t.dir.path("s" + std::to_string(i)), {});
    shards.push_back(t.dir.path("s" + std::to_string(i)));
  }
  ASSERT_EQ(compiler::read_baked_file(shards[0]).tables.size() + compiler::read_baked_file(shards[1]).tables.size(), 3u)
      << "a1 and a2 fall in different shards (name order a1, a2, b, chalk), each with table a";
  compiler::merge_baked_files({shards[1], shards[0]}, t.dir.path("merged.bb"));
  EXPECT_EQ(read_bytes(t.dir.path("merged.bb")), read_bytes(full));

  // a1 baked alone, then a1 reused with a2 baked anew: one table a, and the full bake's bytes.
  t.bake("inc.bb", {"a1"});
  compiler::BakeOptions reuse;
  reuse.reuse_from = {t.dir.path("inc.bb")};
  const auto both = compiler::select_materials(t.specs, {"a1", "a2"}, "test");
  const compiler::BakeReport r = compiler::bake(both, t.dir.path("inc2.bb"), reuse);
  EXPECT_EQ(r.reused, 1u);
  EXPECT_EQ(read_bytes(t.dir.path("inc2.bb")), read_bytes(t.bake("fresh2.bb", {"a1", "a2"})));
  // Every material reused: the tables come from the earlier file alone.
  reuse.reuse_from = {full};
  const compiler::BakeReport all_reused = compiler::bake(compiler::select_materials(t.specs, {"a2", "b"}, "test"), t.dir.path("inc3.bb"), reuse);
  EXPECT_EQ(all_reused.reused, 2u);
  EXPECT_EQ(read_bytes(t.dir.path("inc3.bb")), read_bytes(t.bake("fresh3.bb", {"a2", "b"})));
}

// A file whose materials are a1 and a2 of `from` (as stored) and whose one table is `table`,
// stored raw or as `compressed` bytes of a zstd frame; its checksums made for it, so that the
// runtime's deeper checks judge the table.
void write_with_table(const std::string& from, const std::string& to, const std::vector<std::uint8_t>& table, bool compressed) {
  compiler::StoredLibrary stored = compiler::read_baked_file(from);
  ASSERT_EQ(stored.tables.size(), 1u);
  compiler::TableSection t;
  t.key = stored.tables[0].key;
  t.compressed = compressed;
  t.raw_size = kValues * sizeof(float);
  t.bytes = table;
  compiler::write_library_file(to, std::move(stored.sections), {std::move(t)});
}

TEST(SharedTable, ADamagedTableFailsEveryMaterialThatNamesItNamingTheTableAndTheProblem) {
  SharedLibrary t;
  const std::string path = t.bake("two.bb", {"a1", "a2", "chalk"});
  std::vector<float> values;
  {
    auto lib = open_library(path);
    const float* rgb = measured_table_of(*lib->find("a1")).rgb;
    values.assign(rgb, rgb + kValues);
  }
  std::vector<std::uint8_t> raw(kValues * sizeof(float));
  std::memcpy(raw.data(), values.data(), raw.size());
  std::vector<std::uint8_t> planes(raw.size());
  fb::split_planes(raw.data(), kValues, sizeof(float), planes.data());
  std::vector<std::uint8_t> frame(ZSTD_compressBound(planes.size()));
  frame.resize(ZSTD_compress(frame.data(), frame.size(), planes.data(), planes.size(), 1));

  auto open_error = [&](const std::vector<std::uint8_t>& table, bool compressed, bool lazy) {
    write_with_table(path, t.dir.path("bad.bb"), table, compressed);
    Library lib;
    std::string error;
    OpenOptions options;
    options.lazy = lazy;
    if (!lib.open(t.dir.path("bad.bb"), &error, options)) return error;
    if (lib.find("chalk") == nullptr) return std::string("chalk failed too");
    if (lib.find("a1", &error) != nullptr) return std::string("no error");
    std::string second;
    if (lib.find("a2", &second) != nullptr) return std::string("a2 loaded");
    return error + " | " + second;
  };
  // The sound table, raw and compressed, opens (and samples the same values).
  EXPECT_EQ(open_error(raw, false, true), "no error");
  EXPECT_EQ(open_error(frame, true, true), "no error");
  // A negative value, a NaN: refused by index, for both materials, eagerly or lazily.
  std::vector<std::uint8_t> bad = raw;
  const float negative = -1.0f;
  std::memcpy(&bad[sizeof(float) * 4000], &negative, sizeof(float));
  std::string e = open_error(bad, false, false);
  EXPECT_NE(e.find("bad.bb: material 0 'a1': measured table 0: has a negative or non-finite value at index 4000"), std::string::npos) << e;
  e = open_error(bad, false, true);
  EXPECT_NE(e.find("'a1': measured table 0: has a negative"), std::string::npos) << e;
  EXPECT_NE(e.find("'a2': measured table 0: has a negative"), std::string::npos) << e;
  // Cut short, cut at every tenth of its length, one byte on, a wrong size: named, never a crash.
  for (std::size_t cut : {std::size_t(0), std::size_t(1), std::size_t(7), frame.size() / 10, frame.size() / 2, frame.size() - 1}) {
    e = open_error(std::vector<std::uint8_t>(frame.begin(), frame.begin() + std::ptrdiff_t(cut)), true, true);
    EXPECT_NE(e.find("'a1': measured table 0: compressed table"), std::string::npos) << "cut at " << cut << ": " << e;
  }
  std::vector<std::uint8_t> longer = frame;
  longer.push_back(0);
  e = open_error(longer, true, true);
  EXPECT_NE(e.find("measured table 0: compressed table"), std::string::npos) << e;
  e = open_error(std::vector<std::uint8_t>(raw.begin(), raw.end() - 4), false, true);
  EXPECT_NE(e.find("measured table 0: table size does not match the directory"), std::string::npos) << e;
  // What the checks above cannot see (a frame that inflates to other valid values) the stored
  // table's checksum does: a byte changed after writing is found.
  write_with_table(path, t.dir.path("bad.bb"), raw, false);
  std::string bytes = read_bytes(t.dir.path("bad.bb"));
  bytes[bytes.size() - 100] ^= 1;
  write_text(t.dir.path("bad.bb"), bytes);
  Library lib;
  EXPECT_FALSE(lib.open(t.dir.path("bad.bb"), &e));
  EXPECT_NE(e.find("'a1': measured table 0: section checksum mismatch: the table is damaged"), std::string::npos) << e;
}

// A merl material written without its table, and a writer asked for a table it was not given.
TEST(SharedTable, AMeasuredMaterialWithoutItsTableIsAnError) {
  SharedLibrary t;
  const std::string path = t.bake("one.bb", {"a1"});
  compiler::StoredLibrary stored = compiler::read_baked_file(path);
  std::vector<compiler::MaterialSection> sections = std::move(stored.sections);
  EXPECT_THROW(compiler::write_library_file(t.dir.path("x.bb"), sections), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(t.dir.path("x.bb")));
  sections[0].table.reset();
  compiler::write_library_file(t.dir.path("x.bb"), std::move(sections));
  Library lib;
  std::string e;
  EXPECT_FALSE(lib.open(t.dir.path("x.bb"), &e));
  EXPECT_NE(e.find("'a1': merl material without a measured table"), std::string::npos) << e;
}

}  // namespace
}  // namespace brdfbake::test
