// The command line as other tools use it (the contract of issue 2): bake, inspect --json and
// sample run the built `brdfbake` binary; errors are one stderr line and a non-zero exit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr const char* kLibrary = R"({ "defaults": { "slices": 12 }, "materials": [
  { "name": "blue-ward", "model": "ward", "params": { "rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1 } },
  { "name": "chalk", "model": "lambert", "params": { "albedo": 0.8 } } ] })";

// README.md's model table is what `brdfbake models --markdown` prints, between its markers: a
// model or parameter changed in the catalogue and not in the README fails here.
TEST(CommandLine, TheReadmesModelTableIsWhatModelsMarkdownPrints) {
  TempDir dir;
  const CliRun r = brdfbake(dir, "models --markdown");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string readme = read_bytes(std::string(BRDFBAKE_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- models:begin", end = "<!-- models:end -->";
  const std::size_t b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "README.md has no " << begin;
  ASSERT_NE(e, std::string::npos) << "README.md has no " << end;
  const std::size_t table = readme.find('\n', b) + 1;
  ASSERT_LE(table, e);
  EXPECT_EQ(readme.substr(table, e - table), r.out) << "update README.md from `brdfbake models --markdown`";
  EXPECT_GE(lines(r.out).size(), std::size_t(2 + kModelCount));
}

TEST(CommandLine, BakeInspectAndSampleFollowTheirContract) {
  TempDir dir;
  write_text(dir.path("lib.json"), kLibrary);
  const std::string baked = dir.path("out.brdfbake");
  const CliRun bake = brdfbake(dir, "bake \"" + dir.path("lib.json") + "\" -o \"" + baked + "\" --threads 2 --slices 10");
  ASSERT_EQ(bake.status, 0) << bake.err;
  ASSERT_TRUE(std::filesystem::exists(baked));

  const CliRun inspect = brdfbake(dir, "inspect \"" + baked + "\" --json");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  for (const char* key : {"\"name\": \"blue-ward\"", "\"name\": \"chalk\"", "\"theta_slices\": 10", "\"mean_trials\"", "\"albedo_min\""})
    EXPECT_NE(inspect.out.find(key), std::string::npos) << key << " missing from:\n" << inspect.out;

  const std::string sample = "sample \"" + baked + "\" --material blue-ward --theta 35 --phi 20 --count 2000 --seed 7";
  const CliRun a = brdfbake(dir, sample), b = brdfbake(dir, sample);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out) << "the same seed gives the same rows";
  const std::vector<std::string> rows = lines(a.out);
  ASSERT_EQ(rows.size(), 2001u);
  EXPECT_EQ(rows[0], "x,y,z,pdf,weight");
  double mean_weight = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    double x, y, z, pdf, weight;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%lf,%lf,%lf,%lf,%lf", &x, &y, &z, &pdf, &weight), 5) << rows[i];
    ASSERT_NEAR(x * x + y * y + z * z, 1.0, 1e-5) << rows[i];
    ASSERT_GT(z, 0) << rows[i];
    ASSERT_TRUE(pdf > 0 && std::isfinite(pdf) && weight >= 0 && std::isfinite(weight)) << rows[i];
    mean_weight += weight / 2000;
  }
  // The mean weight estimates the albedo at wo: the same file through the API, over a rank-1
  // lattice of (u0, u1) (u0 stratified, u1 by the golden ratio), gives it with far less noise.
  auto lib = open_library(baked);
  const Material& ward = *lib->find("blue-ward");
  double albedo = 0;
  const Vec3 wo = incident(35, 20);
  constexpr int kLattice = 200000;
  for (int i = 0; i < kLattice; ++i) {
    const double u0 = (i + 0.5) / kLattice, u1 = std::fmod(i * 0.6180339887498949, 1.0);
    albedo += luminance(ward.sample(wo, float(u0), float(u1)).weight) / kLattice;
  }
  EXPECT_NEAR(mean_weight, albedo, 0.01 * albedo);
  const CliRun blend = brdfbake(dir, sample + " --blend");
  ASSERT_EQ(blend.status, 0) << blend.err;
  EXPECT_EQ(lines(blend.out).size(), 2001u);
}

TEST(CommandLine, ErrorsAreOneLineOnStderrWithANonZeroExitAndNoOutput) {
  TempDir dir;
  write_text(dir.path("bad.json"), R"({ "materials": [ { "name": "x", "model": "ward", "params": { "rho_d": 0.1, "alpha_x": -1 } } ] })");
  const CliRun bad = brdfbake(dir, "bake \"" + dir.path("bad.json") + "\" -o \"" + dir.path("bad.brdfbake") + "\"");
  EXPECT_NE(bad.status, 0);
  EXPECT_EQ(lines(bad.err).size(), 1u) << bad.err;
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("alpha_x"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path("bad.brdfbake")));

  write_text(dir.path("lib.json"), kLibrary);
  ASSERT_EQ(brdfbake(dir, "bake \"" + dir.path("lib.json") + "\" -o \"" + dir.path("ok.brdfbake") + "\" --slices 4").status, 0);
  const CliRun missing = brdfbake(dir, "sample \"" + dir.path("ok.brdfbake") + "\" --material nope --theta 10 --count 5");
  EXPECT_NE(missing.status, 0);
  EXPECT_EQ(lines(missing.err).size(), 1u) << missing.err;
  EXPECT_NE(missing.err.find("nope"), std::string::npos) << missing.err;
  const CliRun below = brdfbake(dir, "sample \"" + dir.path("ok.brdfbake") + "\" --material chalk --theta 95 --count 5");
  EXPECT_NE(below.status, 0);
  EXPECT_NE(below.err.find("--theta"), std::string::npos) << below.err;
  // An unsigned option would read "-1" as 2^64 − 1 samples (the material named here does not
  // exist, so that code without the check fails fast on it instead of sampling for ever).
  const CliRun negative = brdfbake(dir, "sample \"" + dir.path("ok.brdfbake") + "\" --material nope --theta 10 --count -1");
  EXPECT_NE(negative.status, 0);
  EXPECT_NE(negative.err.find("--count: must not be negative"), std::string::npos) << negative.err;
  EXPECT_EQ(negative.out, "");
  // CLI11's Range passes NaN (every comparison with it is false); a NaN n_max split nothing.
  for (const char* n_max : {"nan", "1", "1000.5"}) {
    const CliRun bad_n_max = brdfbake(dir, "bake \"" + dir.path("lib.json") + "\" -o \"" + dir.path("nan.brdfbake") + "\" --n-max " + n_max);
    EXPECT_NE(bad_n_max.status, 0) << n_max;
    EXPECT_NE(bad_n_max.err.find("--n-max: must be in (1, 1000]"), std::string::npos) << bad_n_max.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path("nan.brdfbake"))) << n_max;
  }
}

// A lobe far too sharp for the depth limit (Phong n 10⁵ at depth 1: 1.7·10⁵ trials a sample)
// bakes, with a warning naming the material and what to do; sampling it, most samples give up,
// and `sample` says that is why they failed. The library above gives no such warning.
TEST(CommandLine, ALobeTooSharpForTheDepthLimitIsWarnedOfAndItsGivenUpSamplesAreSaid) {
  TempDir dir;
  write_text(dir.path("lib.json"), kLibrary);
  const CliRun plain = brdfbake(dir, "bake \"" + dir.path("lib.json") + "\" -o \"" + dir.path("plain.brdfbake") + "\" --slices 4");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err.find("too sharp"), std::string::npos) << plain.err;

  write_text(dir.path("sharp.json"), R"({ "defaults": { "slices": 2 }, "materials": [
    { "name": "needle", "model": "phong", "params": { "kd": 0, "ks": 1, "n": 100000 } } ] })");
  const std::string baked = dir.path("sharp.brdfbake");
  const CliRun bake = brdfbake(dir, "bake \"" + dir.path("sharp.json") + "\" -o \"" + baked + "\" --max-depth 1");
  ASSERT_EQ(bake.status, 0) << bake.err;
  EXPECT_NE(bake.err.find("warning: needle: 2 of 2 slices need more than 64 rejection trials"), std::string::npos) << bake.err;
  EXPECT_NE(bake.err.find("too sharp for max_depth 1"), std::string::npos) << bake.err;
  EXPECT_NE(bake.err.find("--max-depth"), std::string::npos) << bake.err;

  const CliRun sample = brdfbake(dir, "sample \"" + baked + "\" --material needle --theta 10 --count 100 --seed 3");
  EXPECT_NE(sample.status, 0);
  ASSERT_EQ(lines(sample.err).size(), 1u) << sample.err;
  EXPECT_NE(sample.err.find("samples of material 'needle' failed"), std::string::npos) << sample.err;
  EXPECT_NE(sample.err.find("gave up after 65535 rejection trials"), std::string::npos) << sample.err;
  EXPECT_EQ(sample.err.find("no energy"), std::string::npos) << sample.err;
}

}  // namespace
}  // namespace brdfbake::test
