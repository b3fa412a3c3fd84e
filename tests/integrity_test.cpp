// Format 6's checksums: no single-bit flip anywhere in a baked file changes what the runtime
// returns without an error. Every bit of a small file (a raw and a compressed section) is
// flipped in turn; each damaged file must fail to open, or open and give back exactly what
// the intact one gives (the flip landed in padding no reader uses). `brdfbake verify` says
// the same from the command line.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "brdfbake/runtime.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// Everything a renderer can get from the file, as bits: per material its name, slices and
// their figures, and samples, pdfs and values at fixed directions and numbers.
std::vector<std::uint32_t> observe(const Library& lib) {
  std::vector<std::uint32_t> out;
  auto put = [&](float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    out.push_back(bits);
  };
  const Vec3 wos[] = {{0, 0, 1}, {0.5f, 0.1f, 0.8602325f}, {0.95f, 0.0f, 0.3122499f}};
  for (std::size_t i = 0; i < lib.size(); ++i) {
    const Material& m = lib.material(i);
    for (char c : m.name()) out.push_back(std::uint32_t(c));
    out.push_back(std::uint32_t(m.slice_count()));
    for (std::size_t s = 0; s < m.slice_count(); ++s) {
      const SliceInfo info = m.slice_info(s);
      put(info.theta), put(info.phi), put(float(info.integral)), put(float(info.envelope));
      out.push_back(info.node_count), out.push_back(info.leaf_count);
    }
    for (const Vec3& wo : wos)
      for (int k = 0; k < 8; ++k) {
        const BsdfSample smp = m.sample(wo, (k + 0.37f) / 8, (k * 5 % 8 + 0.61f) / 8);
        put(smp.wi.x), put(smp.wi.y), put(smp.wi.z), put(smp.pdf), put(smp.weight.r), put(smp.weight.g), put(smp.weight.b);
        out.push_back(std::uint32_t(smp.status)), out.push_back(smp.trials);
        const Vec3 wi{0.3f, -0.2f * k, 0.9f};
        put(m.pdf(wo, wi)), put(m.eval(wo, wi).g);
      }
  }
  return out;
}

TEST(Integrity, NoSingleBitFlipAnywhereChangesWhatTheRuntimeReturns) {
  TempDir dir;
  const std::string file = bake_json(
      dir, library_json({R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}, "slices": 2, "max_depth": 1})",
                         R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.2}, "slices": 2, "max_depth": 2})"}));
  const std::string intact = read_bytes(file);
  Library lib;
  std::string error;
  ASSERT_TRUE(lib.open(file, &error)) << error;
  const std::vector<std::uint32_t> expected = observe(lib);
  lib.close();

  const std::string damaged_path = dir.path("damaged.brdfbake");
  std::size_t rejected = 0, harmless = 0;
  for (std::size_t bit = 0; bit < intact.size() * 8; ++bit) {
    std::string damaged = intact;
    damaged[bit / 8] = static_cast<char>(damaged[bit / 8] ^ (1 << (bit % 8)));
    write_text(damaged_path, damaged);
    Library d;
    std::string why;
    if (!d.open(damaged_path, &why)) {
      ASSERT_NE(why.find(damaged_path), std::string::npos) << why;
      ++rejected;
      continue;
    }
    ASSERT_EQ(observe(d), expected) << "bit " << bit << " of " << intact.size() * 8 << " (byte " << bit / 8
                                    << ") was accepted and changed what the runtime returns";
    ++harmless;
  }
  std::printf("[          ] %zu bytes: %zu flips rejected, %zu accepted (padding), none changed a result\n", intact.size(),
              rejected, harmless);
  EXPECT_GT(rejected, harmless);
}

TEST(Integrity, VerifyChecksTheWholeFileAndNamesTheDamage) {
  TempDir dir;
  const std::string file = bake_json(
      dir, library_json({R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}, "slices": 3})",
                         R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.2}, "slices": 3})"}));
  CliRun ok = brdfbake(dir, "verify \"" + file + "\"");
  EXPECT_EQ(ok.status, 0) << ok.err;
  std::string damaged = read_bytes(file);
  damaged[damaged.size() * 3 / 4] ^= 0x01;
  write_text(dir.path("damaged.brdfbake"), damaged);
  CliRun bad = brdfbake(dir, "verify \"" + dir.path("damaged.brdfbake") + "\"");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("damaged.brdfbake"), std::string::npos) << bad.err;
  EXPECT_EQ(brdfbake(dir, "verify \"" + dir.path("no-such-file") + "\"").status, 1);
}

}  // namespace
}  // namespace brdfbake::test
