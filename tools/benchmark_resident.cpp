// What an opened material costs a renderer in memory, as issue 31 measures it: the growth of the
// process's resident set (file-backed mapped pages included) from before Library::open() to
// after sampling every slice of every material (64 samples a slice at the slice's own incident
// direction, each with its pdf), divided by the materials; beside it the file's bytes a material,
// and, over the same sweep, the mean rejection trials and ns a sample. Each file is measured in
// a fresh process (this program again, with --measure). Without --file, five libraries are
// baked first: 200 isotropic analytic materials (five models, tools/synthetic_library.h), the
// brushed anisotropic Ward–Dür of examples/library.json, and one measured material on each of
// two synthetic MERL-layout tables, smooth (its section compresses to 0.1 MB) and glossy with
// bin noise (3.9 MB; a real table's takes ~11 MB), the glossy one also at measured_precision
// half and as four materials naming it (which share its one table); all at 90 elevations.
// --csv FILE writes the rows as library,materials,file_bytes_per_material,resident_kib_per_material,
// mean_trials,ns_per_sample (tools/figures.sh's memory.csv).
// Usage: brdfbake_resident_benchmark [--file F...] [--csv FILE]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "resident_set.h"
#include "synthetic_library.h"

#include "brdfbake/compiler/bake.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"

using namespace brdfbake;

namespace {

double resident_kib() { return tools::resident_bytes() / 1024; }

Vec3 slice_direction(const SliceInfo& s) {
  const float st = std::sin(s.theta);
  return {st * std::cos(s.phi), st * std::sin(s.phi), std::cos(s.theta)};
}

// One file in this process: prints "materials resident_kib trials ns".
int measure(const std::string& file) {
  const double before = resident_kib();
  Library lib;
  std::string error;
  if (!lib.open(file, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  detail::Pcg32 rng(5);
  double sink = 0;
  for (std::size_t i = 0; i < lib.size(); ++i) {
    const Material& m = lib.material(i);
    for (std::size_t k = 0; k < m.slice_count(); ++k) {
      const Vec3 wo = slice_direction(m.slice_info(k));
      for (int n = 0; n < 64; ++n) {
        const BsdfSample s = m.sample(wo, UniformSource(rng));
        if (s.ok()) sink += m.pdf(wo, s.wi);
      }
    }
  }
  const double grown = resident_kib() - before;
  // The timed sweep: the same directions again, 256 samples a slice.
  std::uint64_t trials = 0, samples = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < lib.size(); ++i) {
    const Material& m = lib.material(i);
    for (std::size_t k = 0; k < m.slice_count(); ++k) {
      const Vec3 wo = slice_direction(m.slice_info(k));
      for (int n = 0; n < 256; ++n) {
        const BsdfSample s = m.sample(wo, UniformSource(rng));
        trials += s.trials, ++samples, sink += s.pdf;
      }
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / double(samples);
  std::printf("%zu %.1f %.4f %.1f %d\n", lib.size(), grown, double(trials) / double(samples), ns, sink > 0);
  return 0;
}

struct Baked {
  std::string label, file;
};

// The default libraries, baked into `dir`.
std::vector<Baked> bake_defaults(const std::filesystem::path& dir) {
  std::vector<Baked> out;
  const std::string analytic = (dir / "analytic.json").string();
  tools::write_synthetic_library(analytic, 200);
  std::ofstream((dir / "brushed.json").string())
      << R"({ "materials": [ { "name": "brushed-ward-duer", "model": "ward", "params": { "rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3, "variant": "duer" } } ] })"
      << "\n";
  tools::write_synthetic_merl_file((dir / "smooth.binary").string(), "smooth");
  tools::write_measured_library((dir / "smooth.json").string(), "smooth.binary", 1);
  tools::write_synthetic_merl_file((dir / "glossy.binary").string(), "glossy");
  tools::write_measured_library((dir / "glossy.json").string(), "glossy.binary", 1);
  tools::write_measured_library((dir / "glossy4.json").string(), "glossy.binary", 4);
  std::ofstream((dir / "glossy_half.json").string())
      << R"({ "defaults": { "measured_precision": "half" }, "materials": [ { "name": "m", "model": "merl", "file": "glossy.binary" } ] })" << "\n";
  for (const auto& [label, name] : {std::pair{"isotropic analytic", "analytic"}, {"anisotropic (brushed Ward-Duer)", "brushed"},
                                    {"measured, smooth table", "smooth"}, {"measured, noisy glossy table", "glossy"},
                                    {"measured, glossy, half precision", "glossy_half"},
                                    {"measured, glossy, 4 on one table", "glossy4"}}) {
    const std::string file = (dir / (std::string(name) + ".brdfbake")).string();
    std::fprintf(stderr, "baking %s ...\n", name);
    compiler::bake_library(compiler::load_material_library((dir / (std::string(name) + ".json")).string(), {}), file, {});
    out.push_back({label, file});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::string one, csv;
  CLI::App app{"Resident memory of opened materials, every slice sampled"};
  app.add_option("--csv", csv, "Write the rows as CSV");
  app.add_option("--file", files, "Baked files (default: five libraries baked first)")->check(CLI::ExistingFile);
  app.add_option("--measure", one, "(internal) measure one file in this process");
  CLI11_PARSE(app, argc, argv);
  if (!one.empty()) return measure(one);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("brdfbake-resident-" + std::to_string(::getpid()));
  std::vector<Baked> libraries;
  if (files.empty()) {
    std::filesystem::create_directories(dir);
    libraries = bake_defaults(dir);
  }
  for (const std::string& f : files) libraries.push_back({std::filesystem::path(f).filename().string(), f});

  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    if (!out) return std::fprintf(stderr, "cannot write %s\n", csv.c_str()), 1;
    out << "library,materials,file_bytes_per_material,resident_kib_per_material,mean_trials,ns_per_sample\n";
  }
  std::printf("%-34s %9s %14s %14s %8s %8s\n", "library", "materials", "file KiB/mat", "resident KiB", "trials", "ns");
  const std::string self = std::filesystem::canonical("/proc/self/exe").string();
  for (const Baked& b : libraries) {
    FILE* p = ::popen(("\"" + self + "\" --measure \"" + b.file + "\"").c_str(), "r");
    double count = 0, kib = 0, trials = 0, ns = 0, ok = 0;
    if (p == nullptr || std::fscanf(p, "%lf %lf %lf %lf %lf", &count, &kib, &trials, &ns, &ok) != 5 || ::pclose(p) != 0 || count < 1) {
      std::fprintf(stderr, "measuring %s failed\n", b.file.c_str());
      return 1;
    }
    const double file_kib = double(std::filesystem::file_size(b.file)) / 1024;
    std::printf("%-34s %9.0f %14.1f %14.1f %8.3f %8.1f\n", b.label.c_str(), count, file_kib / count, kib / count, trials, ns);
    if (out) out << b.label << ',' << count << ',' << file_kib * 1024 / count << ',' << kib / count << ',' << trials << ',' << ns << '\n';
  }
  std::printf("\nresident KiB: growth of the resident set from before open() to after 64 samples (and pdfs) at every\n"
              "slice of every material, file-backed mapped pages included, a material; trials, ns: mean over 256\n"
              "samples a slice after that, one thread.\n");
  if (files.empty()) std::filesystem::remove_all(dir);
  return 0;
}
