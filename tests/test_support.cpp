#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "brdfbake/compiler/bake.h"

namespace brdfbake::test {

TempDir::TempDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "brdfbake-test-XXXXXX").string();
  dir_ = ::mkdtemp(templ.data()) ? templ : throw std::runtime_error("mkdtemp failed");
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string bake_json(const TempDir& dir, const std::string& library_json, int threads) {
  const std::string lib = dir.path("library.json"), out = dir.path("out.brdfbake");
  write_text(lib, library_json);
  const auto specs = compiler::load_material_library(lib, {});
  compiler::BakeOptions options;
  options.threads = threads;
  compiler::bake_library(specs, out, options);
  return out;
}

std::unique_ptr<Library> open_library(const std::string& path) {
  auto lib = std::make_unique<Library>();
  std::string error;
  EXPECT_TRUE(lib->open(path, &error)) << error;
  return lib;
}

Vec3 incident(double theta_deg, double phi_deg) {
  const double t = theta_deg * kPi / 180, p = phi_deg * kPi / 180;
  return {float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t))};
}

}  // namespace brdfbake::test

namespace brdfbake::test {

const std::vector<CatalogueEntry>& analytic_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"lambert", R"({"name": "lambert", "model": "lambert", "params": {"albedo": 0.8}})"},
      {"lewis", R"({"name": "lewis", "model": "lewis", "params": {"kd": 0.3, "ks": 0.6, "n": 50}})"},
      {"blinn", R"({"name": "blinn", "model": "blinn", "params": {"kd": 0.3, "ks": 0.7, "n": 100}})"},
      {"ward", R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})"},
      {"ward_duer_aniso", R"({"name": "ward_duer_aniso", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.25, "variant": "duer"}})", true},
      {"ward_balanced", R"({"name": "ward_balanced", "model": "ward", "params": {"rho_d": 0.2, "rho_s": 0.5, "alpha_x": 0.2, "variant": "balanced"}})"},
      {"cook_torrance", R"({"name": "cook_torrance", "model": "cook_torrance", "params": {"kd": 0.2, "ks": 0.8, "m": 0.2, "n": 1.5}})"},
      {"cook_torrance_f0", R"({"name": "cook_torrance_f0", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.3, "f0": 0.6}})"},
  };
  return all;
}

std::vector<std::string> catalogue_entries() {
  std::vector<std::string> out;
  for (const auto& c : analytic_catalogue()) out.push_back(c.json);
  return out;
}

std::string library_json(const std::vector<std::string>& entries, const std::string& defaults) {
  std::string s = "{ ";
  if (!defaults.empty()) s += "\"defaults\": " + defaults + ", ";
  s += "\"materials\": [";
  for (std::size_t i = 0; i < entries.size(); ++i) s += (i ? ", " : "") + entries[i];
  return s + "] }";
}

}  // namespace brdfbake::test
