// Incremental bake against a full bake, in one run: a 50-material library (five isotropic
// models, parameters varying from entry to entry, every tenth an anisotropic Ward) baked in
// full, then again with nothing changed, then again after one material's parameter changed.
// Each time includes loading the library and writing the file, as `brdfbake bake` does.
// Usage: brdfbake_rebake_benchmark [--materials N] [--threads T] [--slices S]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "brdfbake/compiler/bake.h"

using namespace brdfbake;

namespace {

// Entry i of the library; `changed` alters entry `changed`'s one parameter.
std::string entry(int i, int changed) {
  const double t = i + (i == changed ? 0.5 : 0.0);
  char buf[320];
  switch (i % 10 == 9 ? 5 : i % 5) {
    case 0: std::snprintf(buf, sizeof buf, R"({"name": "m%02d", "model": "lambert", "params": {"albedo": %.4f}})", i, 0.5 + 0.005 * t); break;
    case 1: std::snprintf(buf, sizeof buf, R"({"name": "m%02d", "model": "lewis", "params": {"kd": 0.3, "ks": 0.5, "n": %.3f}})", i, 20 + t); break;
    case 2: std::snprintf(buf, sizeof buf, R"({"name": "m%02d", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": %.4f}})", i, 0.05 + 0.004 * t); break;
    case 3:
      std::snprintf(buf, sizeof buf, R"({"name": "m%02d", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": %.4f, "f0": 0.6}})", i,
                    0.1 + 0.005 * t);
      break;
    case 4: std::snprintf(buf, sizeof buf, R"({"name": "m%02d", "model": "blinn", "params": {"kd": 0.5, "ks": 0.3, "n": %.3f}})", i, 10 + 2 * t); break;
    default:
      std::snprintf(buf, sizeof buf,
                    R"({"name": "m%02d", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": %.4f, "alpha_y": 0.3, "variant": "duer"}})",
                    i, 0.08 + 0.001 * t);
  }
  return buf;
}

void write_library(const std::string& path, int count, int slices, int changed) {
  std::ofstream out(path);
  out << "{ \"defaults\": { \"slices\": " << slices << " }, \"materials\": [\n";
  for (int i = 0; i < count; ++i) out << "  " << entry(i, changed) << (i + 1 < count ? ",\n" : "\n");
  out << "] }\n";
}

struct Run {
  double seconds;
  compiler::BakeReport report;
};

Run timed_bake(const std::string& library, const std::string& out, bool reuse, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const auto materials = compiler::load_material_library(library, {});
  compiler::BakeOptions options;
  options.threads = threads;
  if (reuse) options.reuse_from = {out};
  Run r{0, compiler::bake(materials, out, options)};
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 50, threads = 0, slices = 90;
  CLI::App app{"Incremental bake against a full bake"};
  app.add_option("--materials", count, "Materials in the library")->check(CLI::Range(2, 1000));
  app.add_option("--threads", threads, "Bake threads (default: all cores)");
  app.add_option("--slices", slices, "Elevations per material")->check(CLI::Range(1, 1024));
  CLI11_PARSE(app, argc, argv);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("brdfbake-rebake-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string library = (dir / "lib.json").string(), out = (dir / "lib.brdfbake").string();
  const int changed = count / 3;
  write_library(library, count, slices, -1);
  const Run full = timed_bake(library, out, false, threads);
  const Run same = timed_bake(library, out, true, threads);
  write_library(library, count, slices, changed);
  const Run one = timed_bake(library, out, true, threads);
  std::filesystem::remove_all(dir);

  std::printf("library: %d materials, %d slices each (every tenth anisotropic, 5 azimuths); threads %s\n\n", count, slices,
              threads > 0 ? std::to_string(threads).c_str() : "all");
  std::printf("%-32s %9s %8s %8s %9s\n", "bake", "seconds", "rebuilt", "reused", "vs full");
  auto row = [&](const char* what, const Run& r) {
    std::printf("%-32s %9.3f %8zu %8zu %8.1f%%\n", what, r.seconds, r.report.rebuilt, r.report.reused, 100 * r.seconds / full.seconds);
  };
  row("full (no reuse)", full);
  row("again, nothing changed", same);
  row("again, one material changed", one);
  return 0;
}
