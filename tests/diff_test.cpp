// `brdfbake diff A B [--json]` as scripts use it: exit 0 same, 1 different, 2 trouble; the table
// and the JSON name what changed, parameter by parameter, and how far the sampling moved.
#include <gtest/gtest.h>

#include <flatbuffers/flexbuffers.h>
#include <flatbuffers/idl.h>

#include <string>
#include <vector>

#include "test_support.h"

namespace brdfbake::test {
namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string bake_into(const TempDir& dir, const std::string& name, const std::vector<std::string>& entries) {
  write_text(dir.path(name + ".json"), library_json(entries, R"({"slices": 4})"));
  const CliRun r = brdfbake(dir, "bake " + quoted(dir.path(name + ".json")) + " -o " + quoted(dir.path(name + ".bb")) + " --no-reuse");
  EXPECT_EQ(r.status, 0) << r.err;
  return dir.path(name + ".bb");
}

const char* kChalk = R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}})";
const char* kWard = R"({"name": "blue-ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})";
const char* kWardSharper = R"({"name": "blue-ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.05}})";
const char* kCopper = R"({"name": "copper", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.25, "f0": 0.6}})";
const char* kLewis = R"({"name": "plastic", "model": "lewis", "params": {"kd": 0.4, "ks": 0.5, "n": 60}})";

TEST(Diff, SameFilesAreStatusZeroAndChangesAreNamedWithTheirDistance) {
  TempDir dir;
  const std::string a = bake_into(dir, "a", {kChalk, kWard, kCopper});
  const std::string b = bake_into(dir, "b", {kChalk, kWardSharper, kLewis});
  CliRun same = brdfbake(dir, "diff " + quoted(a) + " " + quoted(a));
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.out.find("unchanged  chalk"), std::string::npos) << same.out;

  CliRun table = brdfbake(dir, "diff " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(table.status, 1) << table.err;
  for (const char* line : {"added      plastic", "removed    copper", "changed    blue-ward", "alpha_x: 0.1 -> 0.05", "unchanged  chalk",
                           "total variation"})
    EXPECT_NE(table.out.find(line), std::string::npos) << line << " missing from:\n" << table.out;

  CliRun json = brdfbake(dir, "diff " + quoted(a) + " " + quoted(b) + " --json");
  EXPECT_EQ(json.status, 1) << json.err;
  flatbuffers::Parser parser;
  flexbuffers::Builder fbb;
  ASSERT_TRUE(parser.ParseFlexBuffer(json.out.c_str(), "diff.json", &fbb)) << parser.error_ << "\n" << json.out;
  const auto root = flexbuffers::GetRoot(fbb.GetBuffer()).AsMap();
  EXPECT_EQ(root["added"].AsVector()[0].AsString().str(), "plastic");
  EXPECT_EQ(root["removed"].AsVector()[0].AsString().str(), "copper");
  EXPECT_EQ(root["unchanged"].AsVector()[0].AsString().str(), "chalk");
  ASSERT_EQ(root["changed"].AsVector().size(), 1u);
  const auto changed = root["changed"].AsVector()[0].AsMap();
  EXPECT_EQ(changed["name"].AsString().str(), "blue-ward");
  const auto param = changed["parameters"].AsVector()[0].AsMap();
  EXPECT_EQ(param["name"].AsString().str(), "alpha_x");
  EXPECT_EQ(param["old"].AsString().str(), "0.1");
  EXPECT_EQ(param["new"].AsString().str(), "0.05");
  // A sharper lobe moves a sizeable share of the density: well above 0, below 1.
  const double worst = changed["distance"].AsMap()["worst"].AsDouble();
  EXPECT_GT(worst, 0.05);
  EXPECT_LT(worst, 1.0);
}

TEST(Diff, AnUnreadableOrDamagedFileIsStatusTwo) {
  TempDir dir;
  const std::string a = bake_into(dir, "a", {kChalk, kWard});
  EXPECT_EQ(brdfbake(dir, "diff " + quoted(a) + " " + quoted(dir.path("missing.bb"))).status, 2);
  std::string damaged = read_bytes(a);
  damaged[damaged.size() / 2] ^= 0x04;
  write_text(dir.path("damaged.bb"), damaged);
  const CliRun r = brdfbake(dir, "diff " + quoted(a) + " " + quoted(dir.path("damaged.bb")));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("damaged.bb"), std::string::npos) << r.err;
  EXPECT_EQ(brdfbake(dir, "diff " + quoted(a)).status, 2);  // a missing argument
}

}  // namespace
}  // namespace brdfbake::test
