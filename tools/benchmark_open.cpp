// Open time and resident memory of a large baked file in the runtime's three ways of loading:
// every material (the default), OpenOptions::materials naming 10, and OpenOptions::lazy with 10
// looked up. Each mode runs in a fresh process (this program again, with --measure), so that
// its resident-set growth is its own; the file is baked first unless it exists.
// Usage: brdfbake_open_benchmark [--materials N] [--file F] [--runs R]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "resident_set.h"
#include "synthetic_library.h"

#include "brdfbake/checksums.h"
#include "brdfbake/compiler/bake.h"
#include "brdfbake/runtime.h"

using namespace brdfbake;

namespace {

double resident_mb() { return tools::resident_bytes() / (1 << 20); }

// One mode in this process: prints "ms MB" (open plus the 10 lookups and a sample from each).
int measure(const std::string& mode, const std::string& file, int count) {
  std::vector<std::string> ten;
  for (int k = 0; k < 10; ++k) ten.push_back(tools::synthetic_name((k * count / 10 + 3) % count));
  OpenOptions options;
  if (mode == "named") options.materials = ten;
  if (mode == "lazy") options.lazy = true;
  const double before = resident_mb();
  const auto start = std::chrono::steady_clock::now();
  Library lib;
  std::string error;
  if (!lib.open(file, &error, options)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  float sink = 0;
  for (const std::string& n : ten) {
    const Material* m = lib.find(n, &error);
    if (m == nullptr) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    sink += m->sample({0.3f, 0.1f, 0.948683f}, 0.4f, 0.6f).pdf;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("%.3f %.2f %g\n", ms, resident_mb() - before, double(sink > 0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 1000, runs = 3;
  std::string file, mode;
  CLI::App app{"Open time and resident memory: every material, 10 named, lazy with 10 looked up"};
  app.add_option("--materials", count, "Materials in the baked file")->check(CLI::Range(10, 100000));
  app.add_option("--file", file, "The baked file (baked first if it does not exist)");
  app.add_option("--runs", runs, "Processes per mode; the best is shown")->check(CLI::Range(1, 50));
  app.add_option("--measure", mode, "(internal) measure one mode in this process");
  CLI11_PARSE(app, argc, argv);
  if (file.empty()) file = (std::filesystem::temp_directory_path() / ("brdfbake-open-synthetic-" + std::to_string(count) + ".brdfbake")).string();
  if (!mode.empty()) return measure(mode, file, count);

  if (!std::filesystem::exists(file)) {
    const std::string library = file + ".json";
    tools::write_synthetic_library(library, count);
    std::fprintf(stderr, "baking %d materials into %s ...\n", count, file.c_str());
    compiler::bake_library(compiler::load_material_library(library, {}), file, {});
  }
  std::printf("file: %s, %d materials, %.1f MB\n\n", file.c_str(), count, double(std::filesystem::file_size(file)) / (1 << 20));
  std::printf("%-34s %10s %14s\n", "mode", "open ms", "resident MB");
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  for (const char* m : {"all", "named", "lazy"}) {
    double best_ms = 1e30, mb = 0;
    for (int r = 0; r < runs; ++r) {
      const std::string command = "\"" + self + "\" --measure " + m + " --file \"" + file + "\" --materials " + std::to_string(count);
      FILE* p = ::popen(command.c_str(), "r");
      double ms = 0, grown = 0, ok = 0;
      if (p == nullptr || std::fscanf(p, "%lf %lf %lf", &ms, &grown, &ok) != 3 || ::pclose(p) != 0) {
        std::fprintf(stderr, "mode %s failed\n", m);
        return 1;
      }
      if (ms < best_ms) best_ms = ms, mb = grown;
    }
    const char* label = std::string(m) == "all" ? "every material" : std::string(m) == "named" ? "10 named (OpenOptions::materials)"
                                                                                               : "lazy, 10 looked up";
    std::printf("%-34s %10.2f %14.2f\n", label, best_ms, mb);
  }
  std::printf("\nopen ms: open() plus 10 find() and one sample each, best of %d processes; resident MB: growth of the\n"
              "process's resident set over that (file-backed mapped pages included), in the same run.\n", runs);

  // What format 6's checksums add to opening every material: XXH3-64 over every byte of the file
  // (more than open hashes: the sections and the directory's values), best of 5.
  std::ifstream in(file, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  double best = 1e30;
  std::uint64_t sum = 0;
  for (int r = 0; r < 5; ++r) {
    const auto start = std::chrono::steady_clock::now();
    sum += fb::section_checksum(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::printf("checksums: XXH3-64 over all %.1f MB of the file in %.2f ms (%s)\n", double(bytes.size()) / (1 << 20), best,
              sum != 0 ? "at most that much of opening every material" : "-");
  return 0;
}
