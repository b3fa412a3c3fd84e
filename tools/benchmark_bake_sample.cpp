// Bake time, bytes, open time, mean trials and sampling cost per material, with uniform and
// cosine-weighted hemisphere sampling (plus one f evaluation, what a renderer pays for a cosine
// sample's weight) measured in the same run; then the same for a full-size measured material in
// the MERL layout (a synthetic table unless one is given). Sampling times are the best of 7
// interleaved rounds, open times the best of 3, all on one CPU (tools/pin_to_cpu.h).
// Usage: brdfbake_benchmark [LIBRARY.json] [MERL.binary] [--cpu N] (default: examples/library.json,
// on the CPU it starts on)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/random.h"
#include "peer_sampler.h"
#include "brdfbake/runtime.h"

#include "pin_to_cpu.h"

using namespace brdfbake;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ns per call of fn(i), one run of n calls.
template <class F>
double ns_once(int n, F&& fn) {
  const auto t = Clock::now();
  for (int i = 0; i < n; ++i) fn(i);
  return seconds_since(t) * 1e9 / n;
}
// Rounds of timed runs: each round runs every timed function once, in turn, and each keeps its
// best run. Interleaving exposes all of them to the same background load (this machine may be
// shared), so the ratios between them stay steady even where the absolute times drift.
constexpr int kTimingRounds = 7;

// A full-size table in the MERL layout: diffuse plus a lobe in θh, channels differing, 3 %
// bin noise (measured data is noisy, which is what makes it hard to compress), and
// unmeasured (negative) bins at θd > 86°.
void write_synthetic_merl(const std::string& path) {
  const std::size_t n = models::kMerlChannelSize;
  std::vector<double> t(3 * n);
  detail::Pcg32 rng(7);
  for (int ih = 0; ih < models::kMerlThetaH; ++ih)
    for (int id = 0; id < models::kMerlThetaD; ++id)
      for (int ip = 0; ip < models::kMerlPhiD; ++ip) {
        const double th = std::pow(ih / 90.0, 2) * kPi / 2, td = id / 90.0 * kPi / 2;
        const std::size_t i = ip + (id + std::size_t(ih) * models::kMerlThetaD) * models::kMerlPhiD;
        for (int c = 0; c < 3; ++c) {
          const double v = (0.15 + 0.1 * c) / kPi + 3.0 * std::exp(-th * th / 0.01) * (1 + td);
          t[c * n + i] = id > 86 ? -1.0 : v * (0.97 + 0.06 * rng.next_double()) / models::kMerlScale[c];
        }
      }
  compiler::write_merl_file(path, t);
}

struct Row {
  compiler::MaterialBakeSummary s60, s90;
  double open_ms = 0, ns_sample = 0, ns_blend = 0, ns_one = 0, ns_uniform = 0, ns_cosine = 0, ns_pdf = 0;
  double rvar_cosine = 0, rvar_sample = 0, rvar_blend = 0, rvar_one = 0;  // relative variance of the weight
};

// Mean over incident directions of Var[w]/E[w]² for the Monte Carlo weight w(wo, u) of one
// sampler (the error of a one-sample estimate of the albedo; cosine sampling is the peer).
template <class Weight>
double relative_variance(const std::vector<Vec3>& wos, Weight&& weight) {
  constexpr int kPerWo = 4000;
  detail::Pcg32 rng(5);
  double total = 0;
  int counted = 0;
  for (std::size_t i = 0; i < wos.size(); i += 16) {
    double sum = 0, sum2 = 0;
    for (int k = 0; k < kPerWo; ++k) {
      const double w = weight(wos[i], float(rng.next_double()), float(rng.next_double()));
      sum += w, sum2 += w * w;
    }
    const double mean = sum / kPerWo;
    if (!(mean > 0)) continue;
    total += std::max(0.0, sum2 / kPerWo / (mean * mean) - 1), ++counted;
  }
  return counted ? total / counted : 0.0;
}

// Bakes one material at 60 and 90 slices on one thread and measures the 90-slice file.
bool measure(const compiler::MaterialSpec& spec60, const compiler::MaterialSpec& spec90, const std::string& dir, Row* row,
             double* sink) {
  compiler::BakeOptions one;
  one.threads = 1;
  const std::string path = dir + "/b90.brdfbake";
  row->s60 = compiler::bake_library({spec60}, dir + "/b60.brdfbake", one)[0];
  row->s90 = compiler::bake_library({spec90}, path, one)[0];
  Library lib, blended;
  std::string error;
  row->open_ms = 1e300;
  for (int run = 0; run < 3; ++run) {  // map, inflate, verify, build the alias tables
    const auto t = Clock::now();
    if (!lib.open(path, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return false;
    }
    row->open_ms = std::min(row->open_ms, seconds_since(t) * 1e3);
  }
  OpenOptions blend, one_evaluation;
  blend.slice_choice = SliceChoice::blend;
  one_evaluation.sampler = SliceSampler::one_evaluation;
  Library single;
  if (!blended.open(path, &error, blend) || !single.open(path, &error, one_evaluation)) return false;
  const Material& m = lib.material(0);
  const Material& mb = blended.material(0);
  const Material& m1 = single.material(0);
  const int n = 200000;  // calls a timed run
  std::vector<Vec3> wos(1024);
  detail::Pcg32 rng(1);
  for (auto& w : wos) {
    const double t = std::acos(rng.next_double() * 0.999 + 0.001), p = rng.next_double() * 2 * kPi;
    w = {float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t))};
  }
  std::vector<float> us(2 * n);
  for (auto& u : us) u = float(rng.next_double());
  auto sample = [&](int k) { *sink += m.sample(wos[k & 1023], us[2 * k], us[2 * k + 1]).weight.r; };
  auto sample_blend = [&](int k) { *sink += mb.sample(wos[k & 1023], us[2 * k], us[2 * k + 1]).weight.r; };
  auto sample_one = [&](int k) { *sink += m1.sample(wos[k & 1023], us[2 * k], us[2 * k + 1]).weight.r; };
  // Uniform hemisphere: z = u0; cosine: pbrt-v4's SampleCosineHemisphere in float (Shirley's
  // concentric disk, then z = sqrt(1 − r²)) followed by one f evaluation for the weight, as a
  // renderer does.
  auto uniform = [&](int k) {
    const double z = us[2 * k], r = std::sqrt(std::max(0.0, 1 - z * z)), p = 2 * kPi * us[2 * k + 1];
    *sink += r * std::cos(p) + r * std::sin(p) + z;
  };
  auto cosine = [&](int k) {
    const Vec3 wi = peers::cosine_hemisphere(us[2 * k], us[2 * k + 1]);
    *sink += m.eval(wos[k & 1023], wi).r * float(kPi);
  };
  auto pdf = [&](int k) { *sink += m.pdf(wos[k & 1023], wos[(k + 7) & 1023]); };
  row->ns_sample = row->ns_blend = row->ns_one = row->ns_uniform = row->ns_cosine = row->ns_pdf = 1e300;
  for (int round = 0; round < kTimingRounds; ++round) {
    row->ns_sample = std::min(row->ns_sample, ns_once(n, sample));
    row->ns_cosine = std::min(row->ns_cosine, ns_once(n, cosine));
    row->ns_blend = std::min(row->ns_blend, ns_once(n, sample_blend));
    row->ns_one = std::min(row->ns_one, ns_once(n, sample_one));
    row->ns_uniform = std::min(row->ns_uniform, ns_once(n, uniform));
    row->ns_pdf = std::min(row->ns_pdf, ns_once(n, pdf));
  }
  auto baked = [](const Material& mat) {
    return [&mat](const Vec3& wo, float u0, float u1) { return double(luminance(mat.sample(wo, u0, u1).weight)); };
  };
  row->rvar_sample = relative_variance(wos, baked(m));
  row->rvar_blend = relative_variance(wos, baked(mb));
  row->rvar_one = relative_variance(wos, baked(m1));
  row->rvar_cosine = relative_variance(wos, [&](const Vec3& wo, float u0, float u1) {
    return double(luminance(m.eval(wo, peers::cosine_hemisphere(u0, u1)))) * kPi;
  });
  return true;
}

void print_row(const Row& r) {
  std::printf("%-22s %-14s %9.3f %9.3f %10zu %10zu %8.2f %7.3f | %8.1f %8.1f %8.1f %6.2f %8.1f %6.2f %8.1f %6.2f %7.1f | %9.3g %9.3g %9.3g %9.3g\n",
              r.s90.name.c_str(), r.s90.model.c_str(), r.s60.cpu_seconds, r.s90.cpu_seconds, r.s60.stored_bytes,
              r.s90.stored_bytes, r.open_ms, r.s90.mean_trials, r.ns_sample, r.ns_uniform, r.ns_cosine,
              r.ns_sample / r.ns_cosine, r.ns_blend, r.ns_blend / r.ns_cosine, r.ns_one, r.ns_one / r.ns_cosine, r.ns_pdf,
              r.rvar_cosine, r.rvar_sample, r.rvar_blend, r.rvar_one);
}

}  // namespace

int run_benchmark(const std::string& library, const std::string& measured_file, int cpu) {
  const std::string dir = (std::filesystem::temp_directory_path() / "brdfbake-bench").string();
  std::filesystem::create_directories(dir);
  std::printf("library %s, one thread per bake; bake s = CPU time of the slices (the file write excluded); %s\n\n",
              library.c_str(), tools::pinned_to(cpu).c_str());
  std::printf("%-22s %-14s %9s %9s %10s %10s %8s %7s | %8s %8s %8s %6s %8s %6s %8s %6s %7s | %9s %9s %9s %9s\n", "material",
              "model", "bake60 s", "bake90 s", "bytes60", "bytes90", "open ms", "trials", "ns/smp", "ns/unif", "ns/cos+f",
              "ratio", "ns/blend", "ratio", "ns/1eval", "ratio", "pdf ns", "rvar cos", "rvar smp", "rvar bld", "rvar 1ev");
  compiler::SettingOverrides o60, o90;
  o60.theta_slices = 60;
  o90.theta_slices = 90;
  double sink = 0;
  auto run = [&](const std::string& lib_path) {
    const auto specs60 = compiler::load_material_library(lib_path, o60);
    const auto specs90 = compiler::load_material_library(lib_path, o90);
    for (std::size_t i = 0; i < specs90.size(); ++i) {
      Row row;
      if (!measure(specs60[i], specs90[i], dir, &row, &sink)) return false;
      print_row(row);
    }
    return true;
  };
  if (!run(library)) return 1;

  // A measured material: its table (3 × 1 458 000 values) is embedded in the baked file.
  std::string merl = measured_file;
  if (merl.empty()) {
    merl = dir + "/synthetic.binary";
    write_synthetic_merl(merl);
  }
  const std::string merl_library = dir + "/merl.json";
  std::FILE* f = std::fopen(merl_library.c_str(), "w");
  if (!f) return 1;
  std::fprintf(f, "{ \"materials\": [ { \"name\": \"%s\", \"model\": \"merl\", \"file\": \"%s\" } ] }\n",
               measured_file.empty() ? "synthetic-merl" : "measured", merl.c_str());
  std::fclose(f);
  if (!run(merl_library)) return 1;

  std::printf("\nns/smp = brdfbake sample with its weight, nearest slice (the default); ns/blend = SliceChoice::blend;\n"
              "ns/1eval = SliceSampler::one_evaluation (nearest).\n");
  std::printf("ratio = that time / (float cosine-weighted sample + one f evaluation); pdf ns = pdf() (nearest).\n");
  std::printf("rvar = Var[w]/E[w]^2 of the sample weight (luminance), mean over 64 incident directions, 4000 samples each:\n"
              "cosine-weighted sampling, brdfbake nearest, blend, one evaluation. Lower is better; equal-time error = rvar x ns.\n");
  std::printf("open ms = Library::open of the 90-slice file (map, inflate, verify, alias tables).\n");
  std::printf("paper (Montes et al. 2008, Table 1): average 62.58 s (60 QTs) and 94.69 s (90 QTs) per BRDF; ~445 KB per "
              "MERL material for 60 QTs.\n");
  return sink == 12345.678 ? 1 : 0;
}

int main(int argc, char** argv) {
  CLI::App app{"brdfbake_benchmark: bake time, bytes and sampling cost per material, beside cosine sampling"};
  std::string library = "examples/library.json", merl;
  app.add_option("library", library, "material library (JSON)")->check(CLI::ExistingFile);
  app.add_option("merl", merl, "a MERL .binary file (default: a synthetic table)")->check(CLI::ExistingFile);
  int cpu = -1;
  tools::add_cpu_option(app, &cpu);
  CLI11_PARSE(app, argc, argv);
  try {
    return run_benchmark(library, merl, tools::pin_as_asked(cpu));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_benchmark: %s\n", e.what());
    return 1;
  }
}
