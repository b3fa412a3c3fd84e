// The paper's Table 1 side by side: bake time per model for 60 and 90 slices on one thread
// here, next to the paper's precomputation times (2008 hardware), with bytes and mean trials.
// Usage: brdfbake_paper_table [LIBRARY.json] [--cpu N] (default: examples/paper_models.json, on
// the CPU it starts on)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "brdfbake/compiler/bake.h"

#include "pin_to_cpu.h"

using namespace brdfbake;

namespace {

struct PaperRow {
  const char* name;
  double s60, s90;
};
// Table 1 of the paper (seconds, "Adaptativa Disco", 60 and 90 quadtrees).
const std::map<std::string, PaperRow> kPaper = {
    {"ashikhmin_shirley", {"Ashikhmin", 57.61, 83.46}}, {"beard_maxwell", {"Beard-Maxwell", 49.08, 74.75}},
    {"blinn", {"Blinn", 32.12, 45.08}},                {"coupled", {"Coupled", 51.25, 76.17}},
    {"htsg", {"He", 300.8, 452.7}},                    {"lafortune", {"Lafortune", 32.33, 40.34}},
    {"lewis", {"Lewis", 32.49, 48.86}},                {"minnaert", {"Minnaert", 35.33, 54.28}},
    {"oren_nayar", {"Oren-Nayar", 28.99, 40.99}},      {"phong", {"Phong", 29.99, 45.69}},
    {"poulin_fournier", {"Poulin-Fournier", 112.7, 160.9}}, {"schlick_double", {"Schlick (D)", 55.17, 82.49}},
    {"schlick_single", {"Schlick (S)", 41.65, 63.03}}, {"strauss", {"Strauss", 38.82, 56.86}},
    {"cook_torrance", {"Cook-Torrance", 38.84, 58.43}}, {"ward", {"Ward", 33.57, 48.99}},
};

double bake_seconds(const compiler::MaterialSpec& spec, const std::string& out, compiler::MaterialBakeSummary* summary) {
  compiler::BakeOptions one;
  one.threads = 1;
  const auto start = std::chrono::steady_clock::now();
  *summary = compiler::bake_library({spec}, out, one)[0];
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int print_table(const std::string& library, int cpu) {
  const std::string out = (std::filesystem::temp_directory_path() / "brdfbake-paper-table.brdfbake").string();
  compiler::SettingOverrides o60, o90;
  o60.theta_slices = 60;
  o90.theta_slices = 90;
  const auto specs60 = compiler::load_material_library(library, o60);
  const auto specs90 = compiler::load_material_library(library, o90);
  std::printf("library %s, one thread; %s\n\n", library.c_str(), tools::pinned_to(cpu).c_str());
  std::printf("%-18s %-16s %7s | %9s %9s %7s | %9s %9s %7s | %9s %7s\n", "material", "paper row", "slices", "ours 60", "paper 60",
              "×", "ours 90", "paper 90", "×", "bytes 90", "trials");
  double sum60 = 0, sum90 = 0, paper60 = 0, paper90 = 0, worst90 = 0;
  int rows = 0;
  for (std::size_t i = 0; i < specs90.size(); ++i) {
    compiler::MaterialBakeSummary s60, s90;
    const double t60 = bake_seconds(specs60[i], out, &s60), t90 = bake_seconds(specs90[i], out, &s90);
    const auto row = kPaper.find(specs90[i].model_name);
    const double p60 = row == kPaper.end() ? 0 : row->second.s60, p90 = row == kPaper.end() ? 0 : row->second.s90;
    char slices[16];
    std::snprintf(slices, sizeof slices, "90x%d", s90.phi_slices);
    std::printf("%-18s %-16s %7s | %9.3f %9.2f %7.0f | %9.3f %9.2f %7.0f | %9zu %7.3f\n", specs90[i].name.c_str(),
                row == kPaper.end() ? "-" : row->second.name, slices, t60, p60, p60 / t60, t90, p90, p90 / t90, s90.stored_bytes,
                s90.mean_trials);
    sum60 += t60, sum90 += t90, paper60 += p60, paper90 += p90, worst90 = std::max(worst90, t90), ++rows;
  }
  std::printf("\naverage: ours %.3f s (60) / %.3f s (90); paper %.2f s / %.2f s over its rows; slowest 90-slice bake %.3f s\n",
              sum60 / rows, sum90 / rows, paper60 / rows, paper90 / rows, worst90);
  return 0;
}

int main(int argc, char** argv) {
  CLI::App app{"brdfbake_paper_table: the paper's Table 1 beside this machine's one-thread bakes"};
  std::string library = "examples/paper_models.json";
  app.add_option("library", library, "material library (JSON)")->check(CLI::ExistingFile);
  int cpu = -1;
  tools::add_cpu_option(app, &cpu);
  CLI11_PARSE(app, argc, argv);
  try {
    return print_table(library, tools::pin_as_asked(cpu));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_paper_table: %s\n", e.what());
    return 1;
  }
}
