// Bake time, bytes, mean trials and sampling cost per material, with uniform and cosine-weighted
// hemisphere sampling (plus one f evaluation, what a renderer pays for a cosine sample's weight)
// measured in the same run. Usage: brdfbake_benchmark [LIBRARY.json] (default: examples/library.json)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"

using namespace brdfbake;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ns per call of fn(i) over n calls.
template <class F>
double ns_per(int n, F&& fn) {
  const auto t = Clock::now();
  for (int i = 0; i < n; ++i) fn(i);
  return seconds_since(t) * 1e9 / n;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string library = argc > 1 ? argv[1] : "examples/library.json";
  const std::string dir = (std::filesystem::temp_directory_path() / "brdfbake-bench").string();
  std::filesystem::create_directories(dir);
  std::printf("library %s, one thread per bake\n\n", library.c_str());
  std::printf("%-22s %-14s %9s %9s %10s %10s %7s | %8s %8s %8s %8s %7s\n", "material", "model", "bake60 s", "bake90 s", "bytes60",
              "bytes90", "trials", "ns/smp", "ns/unif", "ns/cos+f", "ratio", "pdf ns");
  compiler::SettingOverrides o60, o90;
  o60.theta_slices = 60;
  o90.theta_slices = 90;
  const auto specs60 = compiler::load_material_library(library, o60);
  const auto specs90 = compiler::load_material_library(library, o90);
  compiler::BakeOptions one;
  one.threads = 1;
  double sink = 0;
  for (std::size_t i = 0; i < specs90.size(); ++i) {
    const auto s60 = compiler::bake_library({specs60[i]}, dir + "/b60.brdfbake", one);
    const auto s90 = compiler::bake_library({specs90[i]}, dir + "/b90.brdfbake", one);
    Library lib;
    std::string error;
    if (!lib.open(dir + "/b90.brdfbake", &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    const Material& m = lib.material(0);
    const int n = 400000;
    std::vector<Vec3> wos(1024);
    detail::Pcg32 rng(1);
    for (auto& w : wos) {
      const double t = std::acos(rng.next_double() * 0.999 + 0.001), p = rng.next_double() * 2 * kPi;
      w = {float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t))};
    }
    std::vector<float> us(2 * n);
    for (auto& u : us) u = float(rng.next_double());
    const double ns_sample = ns_per(n, [&](int k) { sink += m.sample(wos[k & 1023], us[2 * k], us[2 * k + 1]).weight.r; });
    // Uniform hemisphere: z = u0; cosine: Malley's method. Each followed by one f evaluation
    // for the weight, as a renderer does.
    const double ns_uniform = ns_per(n, [&](int k) {
      const double z = us[2 * k], r = std::sqrt(std::max(0.0, 1 - z * z)), p = 2 * kPi * us[2 * k + 1];
      sink += r * std::cos(p) + r * std::sin(p) + z;
    });
    const double ns_cosine = ns_per(n, [&](int k) {
      const double r = std::sqrt(double(us[2 * k])), p = 2 * kPi * us[2 * k + 1];
      const Vec3 wi{float(r * std::cos(p)), float(r * std::sin(p)), float(std::sqrt(std::max(0.0, 1 - r * r)))};
      sink += m.eval(wos[k & 1023], wi).r * kPi;
    });
    const double ns_pdf = ns_per(n, [&](int k) { sink += m.pdf(wos[k & 1023], wos[(k + 7) & 1023]); });
    std::printf("%-22s %-14s %9.3f %9.3f %10zu %10zu %7.3f | %8.1f %8.1f %8.1f %8.2f %7.1f\n", s90[0].name.c_str(),
                s90[0].model.c_str(), s60[0].cpu_seconds, s90[0].cpu_seconds, s60[0].stored_bytes, s90[0].stored_bytes,
                s90[0].mean_trials, ns_sample, ns_uniform, ns_cosine, ns_sample / ns_cosine, ns_pdf);
  }
  std::printf("\nratio = brdfbake sample (with weight) / (cosine-weighted sample + one f evaluation).\n");
  std::printf("paper (Montes et al. 2008, Table 1): average 62.58 s (60 QTs) and 94.69 s (90 QTs) per BRDF; ~445 KB per "
              "MERL material for 60 QTs.\n");
  return sink == 12345.678 ? 1 : 0;
}
