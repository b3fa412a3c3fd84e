// Library::open with OpenOptions::materials: only the materials a scene names are inflated,
// verified and listed; the others are left as stored. With OpenOptions::lazy, open reads the
// directory only and a material is loaded at its first lookup, once, from any thread.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/file_layout.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

const char* kThree[] = {
    R"({"name": "a-chalk", "model": "lambert", "params": {"albedo": 0.8}})",
    R"({"name": "b-ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})",
    R"({"name": "c-blinn", "model": "blinn", "params": {"kd": 0.5, "ks": 0.4, "n": 60}})",
};

std::string bake_three(const TempDir& dir) {
  return bake_json(dir, library_json({kThree[0], kThree[1], kThree[2]}, R"({"slices": 12})"));
}

// The named materials are there, the others are not, and a named one samples exactly as it does
// from a library opened whole.
TEST(LibraryOpen, OpensOnlyTheMaterialsNamed) {
  TempDir dir;
  const std::string path = bake_three(dir);
  Library whole, part;
  std::string error;
  ASSERT_TRUE(whole.open(path, &error)) << error;
  OpenOptions only;
  only.materials = {"c-blinn", "b-ward", "b-ward"};
  ASSERT_TRUE(part.open(path, &error, only)) << error;
  ASSERT_EQ(part.size(), 2u);
  EXPECT_EQ(part.find("a-chalk"), nullptr);
  ASSERT_NE(part.find("b-ward"), nullptr);
  ASSERT_NE(part.find("c-blinn"), nullptr);
  EXPECT_EQ(part.material(0).name(), "b-ward");
  EXPECT_EQ(part.stored_section_size(0), whole.stored_section_size(1));
  const Vec3 wo = incident(35, 20);
  for (int k = 0; k < 200; ++k) {
    const float u0 = (k + 0.5f) / 200, u1 = float((k * 37) % 200) / 200;
    const BsdfSample a = whole.find("b-ward")->sample(wo, u0, u1), b = part.find("b-ward")->sample(wo, u0, u1);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.wi.x, b.wi.x);
    EXPECT_EQ(a.wi.y, b.wi.y);
    EXPECT_EQ(a.pdf, b.pdf);
  }
}

// Where e's section starts in the file `bytes` (brdfbake/file_layout.h).
std::size_t section_start(const std::string& bytes, const fb::MaterialEntry& e) {
  const auto directory = flatbuffers::GetPrefixedSize(reinterpret_cast<const std::uint8_t*>(bytes.data())) + sizeof(flatbuffers::uoffset_t);
  return static_cast<std::size_t>(fb::section_area_start(directory) + e.section_offset());
}

// A material the scene does not name is not even inflated: its damaged section fails a whole
// open (naming it) and not one that leaves it out.
TEST(LibraryOpen, LeavesADamagedMaterialItWasNotAskedForAlone) {
  TempDir dir;
  const std::string path = bake_three(dir);
  std::string bytes = read_bytes(path);
  const auto* lib = flatbuffers::GetSizePrefixedRoot<fb::Library>(bytes.data());
  const fb::MaterialEntry* chalk = lib->materials()->LookupByKey("a-chalk");
  ASSERT_NE(chalk, nullptr);
  const std::size_t at = section_start(bytes, *chalk);
  const auto size = static_cast<std::size_t>(chalk->section_size());
  ASSERT_GT(size, 64u);
  for (std::size_t k = size / 2 - 32; k < size / 2 + 32; ++k) bytes[at + k] = char(0xff);
  const std::string damaged = dir.path("damaged.brdfbake");
  std::ofstream(damaged, std::ios::binary) << bytes;
  Library library;
  std::string error;
  EXPECT_FALSE(library.open(damaged, &error));
  EXPECT_NE(error.find("a-chalk"), std::string::npos) << error;
  OpenOptions only;
  only.materials = {"b-ward"};
  EXPECT_TRUE(library.open(damaged, &error, only)) << error;
  EXPECT_EQ(library.size(), 1u);
}

// bytes with the middle of `name`'s section overwritten (its checksum no longer matches).
std::string with_damaged_section(std::string bytes, const char* name) {
  const auto* lib = flatbuffers::GetSizePrefixedRoot<fb::Library>(bytes.data());
  const fb::MaterialEntry* e = lib->materials()->LookupByKey(name);
  bytes[section_start(bytes, *e) + std::size_t(e->section_size()) / 2] ^= 0x21;
  return bytes;
}

// Lazy: the open succeeds whatever a section holds; a sound material loads at its first find()
// and samples exactly as from an eager open; the damaged one fails its find(), naming it, and
// every time after; eight threads looking one material up at once all get the same one.
TEST(LibraryOpen, LazyLoadsAMaterialAtItsFirstLookupAndFailsOnlyThatLookup) {
  TempDir dir;
  const std::string path = bake_three(dir);
  const std::string damaged = dir.path("damaged.brdfbake");
  write_text(damaged, with_damaged_section(read_bytes(path), "a-chalk"));
  Library eager, lazy;
  std::string error;
  EXPECT_FALSE(eager.open(damaged, &error));
  ASSERT_TRUE(eager.open(path, &error)) << error;
  OpenOptions options;
  options.lazy = true;
  ASSERT_TRUE(lazy.open(damaged, &error, options)) << error;
  EXPECT_TRUE(lazy.lazy());
  EXPECT_EQ(lazy.size(), 3u);
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::string why;
    EXPECT_EQ(lazy.find("a-chalk", &why), nullptr);
    EXPECT_NE(why.find("a-chalk"), std::string::npos) << why;
    EXPECT_NE(why.find("checksum"), std::string::npos) << why;
  }
  std::string why;
  EXPECT_EQ(lazy.find("no-such", &why), nullptr);
  EXPECT_NE(why.find("'no-such'"), std::string::npos) << why;

  std::vector<const Material*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t) threads.emplace_back([&, t] { seen[t] = lazy.find("b-ward"); });
  for (auto& t : threads) t.join();
  ASSERT_NE(seen[0], nullptr);
  for (const Material* m : seen) EXPECT_EQ(m, seen[0]);
  const Vec3 wo = incident(35, 20);
  for (int k = 0; k < 100; ++k) {
    const float u0 = (k + 0.5f) / 100, u1 = float((k * 37) % 100) / 100;
    const BsdfSample a = eager.find("b-ward")->sample(wo, u0, u1), b = seen[0]->sample(wo, u0, u1);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.wi.x, b.wi.x);
    EXPECT_EQ(a.pdf, b.pdf);
  }
  EXPECT_EQ(&lazy.material(1), seen[0]);  // material(i) serves the loaded one
}

// A name the file lacks fails the open with one line naming the file and the name.
TEST(LibraryOpen, ANameTheFileLacksFailsTheOpen) {
  TempDir dir;
  const std::string path = bake_three(dir);
  OpenOptions only;
  only.materials = {"b-ward", "teflon"};
  Library library;
  std::string error;
  EXPECT_FALSE(library.open(path, &error, only));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("'teflon'"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_EQ(library.size(), 0u);
  EXPECT_EQ(library.find("b-ward"), nullptr);
}

// Rejection sampling lets the inflated section go after open; section_data() inflates it again
// on its first call, once for all threads, into the bytes a one-evaluation library keeps, and
// the material samples as it did before.
TEST(LibraryOpen, SectionDataIsInflatedAgainAfterOpenLetItGo) {
  TempDir dir;
  const std::string path = bake_three(dir);
  auto kept = open_library(path, SliceChoice::nearest, SliceSampler::one_evaluation);
  auto let_go = open_library(path);
  for (std::size_t i = 0; i < let_go->size(); ++i) {
    const Material& m = let_go->material(i);
    const Vec3 wo = incident(30);
    detail::Pcg32 before_rng(9), after_rng(9);
    const BsdfSample before = m.sample(wo, UniformSource(before_rng));
    std::vector<const std::uint8_t*> seen(8);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < seen.size(); ++t) threads.emplace_back([&, t] { seen[t] = m.section_data(); });
    for (std::thread& t : threads) t.join();
    ASSERT_NE(seen[0], nullptr);
    for (const std::uint8_t* p : seen) EXPECT_EQ(p, seen[0]) << "one copy for all threads";
    const Material& k = kept->material(i);
    ASSERT_EQ(m.section_size(), k.section_size());
    EXPECT_TRUE(std::equal(seen[0], seen[0] + m.section_size(), k.section_data())) << m.name();
    EXPECT_EQ(m.slice_info(3).node_count, flatbuffers::GetRoot<fb::MaterialData>(seen[0])->slices()->Get(3)->nodes()->size());
    const BsdfSample after = m.sample(wo, UniformSource(after_rng));
    EXPECT_EQ(before.wi.x, after.wi.x);
    EXPECT_EQ(before.pdf, after.pdf);
  }
}

}  // namespace
}  // namespace brdfbake::test
