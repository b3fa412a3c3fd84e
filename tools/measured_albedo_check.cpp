// Accuracy and cost of a measured material's albedo: for every slice of a bake, the albedo the
// bake stores (compiler::directional_albedo, the rule of albedo/measured_albedo.h) against a
// stratified reference over the half vector (every θh bin in R strata, the azimuth in C, one
// jittered point each, looked up as the runtime does), with the time the rule took. Tables are
// MERL files given, or synthetic ones (tools/synthetic_library.h; default all five kinds).
// Usage: brdfbake_measured_albedo_check [--merl FILE...] [--synthetic KIND...] [--slices N]
//                                       [--rows R] [--columns C]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "synthetic_library.h"

#include "albedo/albedo_quadrature.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/models.h"
#include "brdfbake/random.h"
#include "tree/quadtree_builder.h"

using namespace brdfbake;

namespace {

double stratified_albedo(const BrdfModel& brdf, const Dir& wo, int rows, int columns) {
  detail::Pcg32 rng(19);
  auto theta_h_edge = [](int i) { return double(i) * i / (90.0 * 90.0) * kPi / 2; };
  double total = 0;
  for (int ih = 0; ih < models::kMerlThetaH; ++ih) {
    const double lo = theta_h_edge(ih), step = (theta_h_edge(ih + 1) - lo) / rows;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const double th = lo + (r + rng.next_double()) * step, ph = -kPi + (c + rng.next_double()) * 2 * kPi / columns;
        const Dir h{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
        const double k = dot(wo, h);
        const Dir wi{2 * k * h.x - wo.x, 2 * k * h.y - wo.y, 2 * k * h.z - wo.z};
        if (k > 0 && wi.z > 0) total += brdf.eval_luminance(wi, wo) * wi.z * 4 * k * std::sin(th) * step;
      }
  }
  return total * 2 * kPi / columns;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files, kinds;
  int slices = 90, rows = 32, columns = 4096;
  CLI::App app{"A measured material's albedo per slice against a stratified reference"};
  app.add_option("--merl", files, "MERL binary files")->check(CLI::ExistingFile);
  app.add_option("--synthetic", kinds, "Synthetic tables (default, without --merl: all)")
      ->check(CLI::IsMember({"smooth", "glossy", "sheen", "retro", "holes"}));
  app.add_option("--slices", slices, "Slices of the bake, 0° to 90° exclusive")->check(CLI::Range(1, 1024));
  app.add_option("--rows", rows, "Reference strata per θh bin")->check(CLI::Range(1, 1024));
  app.add_option("--columns", columns, "Reference strata in azimuth")->check(CLI::Range(1, 1 << 20));
  CLI11_PARSE(app, argc, argv);
  if (files.empty() && kinds.empty()) kinds = {"smooth", "glossy", "sheen", "retro", "holes"};
  std::vector<std::string> written;
  for (const std::string& kind : kinds) {
    written.push_back((std::filesystem::temp_directory_path() / ("brdfbake-" + kind + ".binary")).string());
    tools::write_synthetic_merl_file(written.back(), kind);
    files.push_back(written.back());
  }
  for (const std::string& file : files) {
    const std::vector<float> rgb = compiler::read_merl_file(file, file);
    BrdfModel brdf;
    BrdfModel::from_coefficients(ModelId::merl, nullptr, 0, rgb.data(), &brdf);
    std::printf("%s\n%8s %14s %14s %11s %9s\n", file.c_str(), "theta", "albedo", "reference", "rel error", "ms");
    double worst = 0, seconds = 0;
    for (int k = 0; k < slices; ++k) {
      const double theta = compiler::slice_theta(k, slices);
      const Dir wo{std::sin(theta), 0, std::cos(theta)};
      std::uint64_t evaluations = 0;
      const auto start = std::chrono::steady_clock::now();
      const double albedo = compiler::directional_albedo(brdf, wo, false, &evaluations);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const double reference = stratified_albedo(brdf, wo, rows, columns), error = albedo / reference - 1;
      worst = std::max(worst, std::fabs(error)), seconds += ms / 1000;
      std::printf("%8.3f %14.8f %14.8f %11.2e %9.1f\n", theta * 180 / kPi, albedo, reference, error, ms);
      std::fflush(stdout);
    }
    std::printf("worst |rel error| %.2e; the rule took %.2f s for %d slices on one core\n\n", worst, seconds, slices);
  }
  for (const std::string& file : written) std::filesystem::remove(file);
  return 0;
}
