// The bake as a build step (issue 29): an incremental bake reuses exactly the materials whose
// key matches and writes the file a full bake writes; --only and --scene narrow it; shards
// merge into the full bake's bytes; --depfile names what the output depends on. All through
// the built `brdfbake` command, as build systems call it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/runtime.h"
#include "output/baked_file_reader.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// Four small isotropic materials and one anisotropic, 4 elevations: small enough to bake
// many times in one test.
std::vector<std::string> entries() {
  return {R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}})",
          R"({"name": "blue-ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})",
          R"({"name": "plastic", "model": "lewis", "params": {"kd": 0.4, "ks": 0.5, "n": 60}})",
          R"({"name": "brushed", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3}, "phi_slices": 4})",
          R"({"name": "copper", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.25, "f0": 0.6}})"};
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// Writes `lib` as dir/NAME.json and bakes it to dir/OUT with `flags`; returns the run.
CliRun bake(const TempDir& dir, const std::vector<std::string>& lib, const std::string& out, const std::string& flags = "",
            const std::string& name = "lib") {
  write_text(dir.path(name + ".json"), library_json(lib, R"({"slices": 4})"));
  return brdfbake(dir, "bake " + quoted(dir.path(name + ".json")) + " -o " + quoted(dir.path(out)) + " --threads 2 " + flags);
}

std::string last_line(const CliRun& r) {
  const std::vector<std::string> all = lines(r.out);
  return all.empty() ? std::string() : all.back();
}

TEST(IncrementalBake, ReusesWhatIsUnchangedAndWritesTheFullBakesBytes) {
  TempDir dir;
  std::vector<std::string> lib = entries();
  CliRun r = bake(dir, lib, "out.bb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 5, reused 0, removed 0");
  const std::string first = read_bytes(dir.path("out.bb"));

  r = bake(dir, lib, "out.bb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 0, reused 5, removed 0");
  EXPECT_EQ(read_bytes(dir.path("out.bb")), first);

  lib[1] = R"({"name": "blue-ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.12}})";
  r = bake(dir, lib, "out.bb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 1, reused 4, removed 0");
  ASSERT_EQ(bake(dir, lib, "fresh.bb", "--no-reuse").status, 0);
  EXPECT_EQ(read_bytes(dir.path("out.bb")), read_bytes(dir.path("fresh.bb")));
  EXPECT_NE(read_bytes(dir.path("out.bb")), first);

  lib.erase(lib.begin() + 2);  // plastic
  r = bake(dir, lib, "out.bb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 0, reused 4, removed 1");
  ASSERT_EQ(bake(dir, lib, "fresh.bb", "--no-reuse").status, 0);
  EXPECT_EQ(read_bytes(dir.path("out.bb")), read_bytes(dir.path("fresh.bb")));

  // A setting is part of the key: a command-line override rebuilds everything.
  r = bake(dir, lib, "out.bb", "--n-max 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 4, reused 0, removed 0");

  // --reuse takes the materials from another file; --no-reuse takes none.
  r = bake(dir, lib, "other.bb", "--reuse " + quoted(dir.path("fresh.bb")));
  EXPECT_EQ(last_line(r), "rebuilt 0, reused 4, removed 0");
  r = bake(dir, lib, "other.bb", "--no-reuse");
  EXPECT_EQ(last_line(r), "rebuilt 4, reused 0, removed 0");
  EXPECT_EQ(read_bytes(dir.path("other.bb")), read_bytes(dir.path("fresh.bb")));
}

// Every byte of a reused file's directory and sections: a damaged section is never carried
// over. The bake warns, rebuilds, and writes the full bake's bytes.
TEST(IncrementalBake, ADamagedEarlierFileIsRebuiltNotCopied) {
  TempDir dir;
  const std::vector<std::string> lib = entries();
  ASSERT_EQ(bake(dir, lib, "out.bb").status, 0);
  const std::string good = read_bytes(dir.path("out.bb"));
  std::string damaged = good;
  damaged[damaged.size() / 2] ^= 0x10;  // inside a section
  write_text(dir.path("out.bb"), damaged);
  const CliRun r = bake(dir, lib, "out.bb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 5, reused 0, removed 0");
  EXPECT_NE(r.err.find("nothing is reused"), std::string::npos) << r.err;
  EXPECT_EQ(read_bytes(dir.path("out.bb")), good);
}

// The key holds a measured file's values, not its time stamp: touching it reuses, changing one
// value rebuilds.
TEST(IncrementalBake, AMeasuredFilesContentDecidesReuse) {
  TempDir dir;
  std::vector<double> table(3 * 90 * 90 * 180, 0.01);
  compiler::write_merl_file(dir.path("m.binary"), table);
  const std::vector<std::string> lib = {R"({"name": "measured", "model": "merl", "file": "m.binary", "slices": 2})"};
  ASSERT_EQ(last_line(bake(dir, lib, "out.bb")), "rebuilt 1, reused 0, removed 0");
  std::filesystem::last_write_time(dir.path("m.binary"), std::filesystem::file_time_type::clock::now());
  EXPECT_EQ(last_line(bake(dir, lib, "out.bb")), "rebuilt 0, reused 1, removed 0");
  table[12345] = 0.02;
  compiler::write_merl_file(dir.path("m.binary"), table);
  EXPECT_EQ(last_line(bake(dir, lib, "out.bb")), "rebuilt 1, reused 0, removed 0");
}

TEST(IncrementalBake, OnlyAndSceneBakeJustTheNamedMaterials) {
  TempDir dir;
  const std::vector<std::string> lib = entries();
  CliRun r = bake(dir, lib, "only.bb", "--only chalk,copper");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(last_line(r), "rebuilt 2, reused 0, removed 0");
  Library only;
  std::string error;
  ASSERT_TRUE(only.open(dir.path("only.bb"), &error)) << error;
  ASSERT_EQ(only.size(), 2u);
  EXPECT_NE(only.find("chalk"), nullptr);
  EXPECT_NE(only.find("copper"), nullptr);

  write_text(dir.path("scene.json"), R"(["copper", "chalk"])");
  ASSERT_EQ(bake(dir, lib, "scene_json.bb", "--scene " + quoted(dir.path("scene.json"))).status, 0);
  write_text(dir.path("scene.txt"), "  chalk\n\ncopper  \n");
  ASSERT_EQ(bake(dir, lib, "scene_txt.bb", "--scene " + quoted(dir.path("scene.txt"))).status, 0);
  EXPECT_EQ(read_bytes(dir.path("scene_json.bb")), read_bytes(dir.path("only.bb")));
  EXPECT_EQ(read_bytes(dir.path("scene_txt.bb")), read_bytes(dir.path("only.bb")));

  r = bake(dir, lib, "bad.bb", "--only chalk,nosuch");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'nosuch'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("bad.bb")));
  write_text(dir.path("bad_scene.txt"), "chalk\nmissing-one\n");
  r = bake(dir, lib, "bad.bb", "--scene " + quoted(dir.path("bad_scene.txt")));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'missing-one'"), std::string::npos) << r.err;
}

// `from`'s materials written to `to` as another generator made them, checksums and all.
void write_other_generator_copy(const std::string& from, const std::string& to, const std::string& generator) {
  compiler::StoredLibrary stored = compiler::read_baked_file(from);
  compiler::write_library_file(to, std::move(stored.sections), std::move(stored.tables), generator);
}

TEST(Shards, MergeInAnyOrderIntoTheFullBakesBytes) {
  TempDir dir;
  const std::vector<std::string> lib = entries();
  ASSERT_EQ(bake(dir, lib, "full.bb").status, 0);
  std::size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const CliRun r = bake(dir, lib, "shard" + std::to_string(i) + ".bb", "--shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.status, 0) << r.err;
    Library shard;
    std::string error;
    ASSERT_TRUE(shard.open(dir.path("shard" + std::to_string(i) + ".bb"), &error)) << error;
    EXPECT_GE(shard.size(), 1u);  // 5 materials over 3 shards: 2, 2, 1
    EXPECT_LE(shard.size(), 2u);
    total += shard.size();
  }
  EXPECT_EQ(total, 5u);
  const std::string s0 = quoted(dir.path("shard0.bb")), s1 = quoted(dir.path("shard1.bb")), s2 = quoted(dir.path("shard2.bb"));
  for (const std::string& order : {s0 + " " + s1 + " " + s2, s2 + " " + s0 + " " + s1}) {
    const CliRun m = brdfbake(dir, "merge " + order + " -o " + quoted(dir.path("merged.bb")));
    ASSERT_EQ(m.status, 0) << m.err;
    EXPECT_EQ(read_bytes(dir.path("merged.bb")), read_bytes(dir.path("full.bb"))) << order;
  }

  CliRun twice = brdfbake(dir, "merge " + s0 + " " + s1 + " " + s0 + " -o " + quoted(dir.path("bad.bb")));
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.err.find("is also in"), std::string::npos) << twice.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("bad.bb")));

  // A shard of another brdfbake build: shard 1's sections under another generator.
  write_other_generator_copy(dir.path("shard1.bb"), dir.path("other.bb"), "brdfbake 0.0.9 (bake source 0123456789abcdef)");
  const CliRun mixed = brdfbake(dir, "merge " + s0 + " " + quoted(dir.path("other.bb")) + " -o " + quoted(dir.path("bad.bb")));
  EXPECT_EQ(mixed.status, 1);
  EXPECT_NE(mixed.err.find("format version"), std::string::npos) << mixed.err;

  EXPECT_EQ(bake(dir, lib, "bad.bb", "--shard 3/3").status, 1);
  EXPECT_EQ(bake(dir, lib, "bad.bb", "--shard 1").status, 1);
}

TEST(Depfile, NamesTheOutputTheLibraryAndEveryMeasuredFile) {
  TempDir dir;
  compiler::write_merl_file(dir.path("m.binary"), std::vector<double>(3 * 90 * 90 * 180, 0.01));
  std::vector<std::string> lib = entries();
  lib.push_back(R"({"name": "measured", "model": "merl", "file": "m.binary", "slices": 2})");
  const CliRun r = bake(dir, lib, "out.bb", "--depfile " + quoted(dir.path("out.d")));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string dep = read_bytes(dir.path("out.d"));
  const std::string canonical = std::filesystem::canonical(dir.path("")).string();
  EXPECT_EQ(dep.rfind(canonical + "/out.bb:", 0), 0u) << dep;
  EXPECT_NE(dep.find(canonical + "/lib.json"), std::string::npos) << dep;
  EXPECT_NE(dep.find(canonical + "/m.binary"), std::string::npos) << dep;
}

}  // namespace
}  // namespace brdfbake::test
