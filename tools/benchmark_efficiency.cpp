// Time against error without light: per material and sampler — brdfbake's rejection and
// one-evaluation samplers, every peer of tools/peers, and for isotropic materials the table
// peers (the tabulated and piecewise-linear grids at the bytes the material's section takes in
// the file, Lawrence's adaptive CDFs and factorisation) — the relative variance of the f·cos
// weight Var[w]/E[w]² (the squared relative error of a one-sample estimate of the albedo), the
// ns a sample with its weight, and their product, the variance at equal time (lower is better).
// Prints a table and writes efficiency.csv (sampler,model,material,ns_per_sample,
// relative_variance,product) when --csv is given. One CPU (tools/pin_to_cpu.h); 64 incident
// directions, 4 000 samples each for the variance, 200 000 timed samples in 5 interleaved
// rounds, the best kept.
// With --merl FILE (or --merl synthetic: tools/synthetic_library.h's noisy glossy table) a
// measured material on that table is added, and the table's memory is printed beside it.
// With --table3 FILE the measured materials' rows go to FILE too (the paper's Table 3:
// sampler,material,ns_per_sample,relative_variance,bytes — bytes the sampler holds beside the
// table f reads: the section in the file for brdfbake, its tables for a peer, none for the
// analytic ones). --quick: 16 directions, 1 000 samples each, 20 000 timed samples in 2 rounds.
// Usage: brdfbake_efficiency_benchmark [LIBRARY.json] [--merl FILE|synthetic] [--csv FILE]
//          [--table3 FILE] [--quick] [--cpu N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/model_catalogue.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "peer_sampler.h"
#include "pin_to_cpu.h"
#include "synthetic_library.h"

using namespace brdfbake;

namespace {

std::string model_name(ModelId id) {
  for (const compiler::ModelTable& t : compiler::model_tables())
    if (t.model == id) return t.id;
  return "?";
}

// One sampler's weight (luminance) for wo from three uniforms.
using Weight = std::function<double(const Vec3&, float, float, float)>;
struct Sampler {
  std::string name;
  Weight weight;
  std::size_t bytes = 0;  // the tables it holds beside f's own (brdfbake: its section in the file)
};
struct Figures {
  double ns = 1e300, rvar = 0;
};

// How many samples the figures take (--quick divides them).
struct Effort {
  int directions = 64, per_direction = 4000, calls = 200000, rounds = 5;
};

std::vector<Vec3> incident_directions(int count) {
  std::vector<Vec3> wos(count);
  detail::Pcg32 rng(1);
  for (auto& w : wos) {
    const double t = std::acos(rng.next_double() * 0.999 + 0.001), p = rng.next_double() * 2 * kPi;
    w = {float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t))};
  }
  return wos;
}

// Mean over the directions of Var[w]/E[w]² (failed samples weigh 0).
double relative_variance(const std::vector<Vec3>& wos, const Weight& weight, int kPerWo) {
  detail::Pcg32 rng(5);
  double total = 0;
  int counted = 0;
  for (const Vec3& wo : wos) {
    double sum = 0, sum2 = 0;
    for (int k = 0; k < kPerWo; ++k) {
      const double w = weight(wo, float(rng.next_double()), float(rng.next_double()), float(rng.next_double()));
      sum += w, sum2 += w * w;
    }
    const double mean = sum / kPerWo;
    if (mean > 0) total += std::max(0.0, sum2 / kPerWo / (mean * mean) - 1), ++counted;
  }
  return counted ? total / counted : 0.0;
}

void time_rounds(const std::vector<Sampler>& samplers, const std::vector<Vec3>& wos, const Effort& effort, std::vector<Figures>* out) {
  const int kCalls = effort.calls, kRounds = effort.rounds;
  std::vector<float> us(3 * kCalls);
  detail::Pcg32 rng(3);
  for (float& u : us) u = float(rng.next_double());
  double sink = 0;
  for (int round = 0; round < kRounds; ++round)
    for (std::size_t s = 0; s < samplers.size(); ++s) {
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < kCalls; ++i) sink += samplers[s].weight(wos[i % wos.size()], us[3 * i], us[3 * i + 1], us[3 * i + 2]);
      const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / kCalls;
      (*out)[s].ns = std::min((*out)[s].ns, ns);
    }
  if (sink == 12345.678) std::puts("");
}

}  // namespace

int main(int argc, char** argv) {
  std::string library = "examples/library.json", csv, merl, table3;
  int cpu = -1;
  bool quick = false;
  CLI::App app{"Weight variance, ns a sample and their product per sampler and material"};
  app.add_option("library", library, "Material library (default: examples/library.json)")->check(CLI::ExistingFile);
  app.add_option("--csv", csv, "Write the figures as CSV (efficiency.csv)");
  app.add_option("--merl", merl, "Add a measured material: a MERL file, or 'synthetic'");
  app.add_option("--table3", table3, "Write the measured materials' figures as CSV (table3.csv)");
  app.add_flag("--quick", quick, "Fewer samples: a smoke run");
  tools::add_cpu_option(app, &cpu);
  CLI11_PARSE(app, argc, argv);
  try {
    cpu = tools::pin_as_asked(cpu);
    const std::string baked = (std::filesystem::temp_directory_path() / "brdfbake-efficiency.brdfbake").string();
    std::vector<compiler::MaterialSpec> specs = compiler::load_material_library(library, {});
    const auto dir = std::filesystem::temp_directory_path();
    if (!merl.empty()) {
      if (merl == "synthetic") {
        merl = (dir / "brdfbake-efficiency-glossy.binary").string();
        tools::write_synthetic_merl_file(merl, "glossy");
      }
      const std::string measured = (dir / "brdfbake-efficiency-merl.json").string();
      std::ofstream(measured) << "{ \"materials\": [ { \"name\": \"measured\", \"model\": \"merl\", \"file\": \""
                              << std::filesystem::absolute(merl).string() << "\" } ] }\n";
      for (auto& spec : compiler::load_material_library(measured, {})) specs.push_back(std::move(spec));
    }
    compiler::bake_library(specs, baked, {});
    Library rejection, one_evaluation;
    std::string error;
    OpenOptions one;
    one.sampler = SliceSampler::one_evaluation;
    if (!rejection.open(baked, &error) || !one_evaluation.open(baked, &error, one)) throw std::runtime_error(error);
    const Effort effort = quick ? Effort{16, 1000, 20000, 2} : Effort{};
    std::ofstream out, measured_out;
    if (!csv.empty()) {
      out.open(csv);
      if (!out) throw std::runtime_error("cannot write " + csv);
      out << "sampler,model,material,ns_per_sample,relative_variance,product\n";
    }
    if (!table3.empty()) {
      measured_out.open(table3);
      if (!measured_out) throw std::runtime_error("cannot write " + table3);
      measured_out << "sampler,material,ns_per_sample,relative_variance,bytes\n";
    }
    std::printf("library %s, %s\n\n%-22s %-14s %-22s %10s %12s %12s\n", library.c_str(), tools::pinned_to(cpu).c_str(), "material",
                "model", "sampler", "ns/sample", "Var/E^2", "product");
    const std::vector<Vec3> wos = incident_directions(effort.directions);
    for (std::size_t i = 0; i < rejection.size(); ++i) {
      const Material& m = rejection.material(i);
      const Material& m1 = one_evaluation.material(i);
      // The paper's uniform CDF at the memory this material's section takes in the file.
      const std::size_t section = rejection.stored_section_size(i);
      std::vector<Sampler> samplers = {
          {"brdfbake rejection", [&m](const Vec3& wo, float u0, float u1, float) { return double(luminance(m.sample(wo, u0, u1).weight)); },
           section},
          {"brdfbake one-eval", [&m1](const Vec3& wo, float u0, float u1, float) { return double(luminance(m1.sample(wo, u0, u1).weight)); },
           section}};
      auto peers = peers::peers_for(m);
      if (!m.brdf().anisotropic()) {
        peers.push_back(peers::tabulated_cdf(m, section));
        peers.push_back(peers::piecewise_linear(m, section));
        peers.push_back(peers::adaptive_cdf(m));
        peers.push_back(peers::factored(m));
      }
      if (m.model() == ModelId::merl)
        std::printf("(measured: its section %.1f MB in the file, the tabulated CDF at that size)\n",
                    double(section) / (1 << 20));
      for (const auto& p : peers)
        samplers.push_back({p->name(),
                            [&p](const Vec3& wo, float u0, float u1, float u2) {
                              const peers::PeerSample s = p->sample(wo, u0, u1, u2);
                              return s.ok ? double(luminance(s.weight)) : 0.0;
                            },
                            p->bytes()});
      std::vector<Figures> figures(samplers.size());
      time_rounds(samplers, wos, effort, &figures);
      const std::string model = model_name(m.model());
      for (std::size_t s = 0; s < samplers.size(); ++s) {
        figures[s].rvar = relative_variance(wos, samplers[s].weight, effort.per_direction);
        const double product = figures[s].rvar * figures[s].ns;
        std::printf("%-22s %-14s %-22s %10.1f %12.4g %12.4g\n", std::string(m.name()).c_str(), model.c_str(), samplers[s].name.c_str(),
                    figures[s].ns, figures[s].rvar, product);
        if (out) out << samplers[s].name << ',' << model << ',' << m.name() << ',' << figures[s].ns << ',' << figures[s].rvar << ',' << product << '\n';
        if (measured_out && m.model() == ModelId::merl) {
          measured_out << samplers[s].name << ',' << m.name() << ',' << figures[s].ns << ',' << figures[s].rvar << ',' << samplers[s].bytes << '\n';
        }
      }
      std::fflush(stdout);
    }
    std::printf("\nVar/E^2: of the luminance weight f cos / pdf, mean over %d incident directions (%d samples each);\n"
                "product: the variance at equal time, ns x Var/E^2 (lower is better). No light: a renderer's error also\n"
                "carries the incoming radiance, where the cost of a sample weighs more.\n",
                effort.directions, effort.per_direction);
    std::filesystem::remove(baked);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_efficiency_benchmark: %s\n", e.what());
    return 1;
  }
  return 0;
}
