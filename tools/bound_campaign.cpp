// A bound campaign: random valid materials of each model (optionally one parameter held in a
// band, e.g. lobe exponents near the grids' width), each with random bake settings, baked and
// opened as a user would, then every leaf probed at random points, a quarter of them within
// ~1e-6 of the leaf's sides (where crests slip between the grids). A probe with g above its
// leaf's bound is a bug; each is printed as a library entry with its slice and point.
// Not a test: it explores, and its random materials change with the seed and the count.
// Usage: brdfbake_bound_campaign [--model ID]... [--count N] [--seed S] [--band NAME=LO:HI]
//        [--probes N] [--threads N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/bake.h"
#include "brdfbake/compiler/random_material.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "brdfbake/slice_incident.h"

using namespace brdfbake;

namespace {

struct Options {
  std::vector<std::string> models;
  int count = 20, probes = 48, threads = 0;
  std::uint64_t seed = 1;
  compiler::RandomDraw draw;
};

// Random settings of one material, as library fields: 2–12 elevations, 4–16 azimuths over
// the full turn, depth 2–6, n_max 1.05–4.
std::string with_random_settings(const std::string& entry, detail::Pcg32& rng) {
  const int slices = 2 + int(rng.next_u32() % 11), phi = 4 * (1 + int(rng.next_u32() % 4)), depth = 2 + int(rng.next_u32() % 5);
  const double n_max = 1.05 + 2.95 * rng.next_double();
  char settings[160];
  std::snprintf(settings, sizeof settings, R"(, "slices": %d, "phi_slices": %d, "max_depth": %d, "n_max": %.17g})", slices, phi, depth, n_max);
  return entry.substr(0, entry.size() - 1) + settings;  // before the entry's closing brace
}

struct Tally {
  std::size_t materials = 0, leaves = 0, probes = 0, over = 0, materials_over = 0;
  double worst = 0;  // largest g / bound − 1
};

// Probes every leaf of material m (baked from `entry`); prints each probe over its bound.
void probe_material(const Material& m, const std::string& entry, int probes, detail::Pcg32& rng, Tally* tally) {
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  const DiskMap map = data->settings()->disk_map() == fb::DiskMap::equal_area ? DiskMap::equal_area : DiskMap::projected;
  bool any = false;
  for (flatbuffers::uoffset_t s = 0; s < data->slices()->size(); ++s) {
    const fb::Slice* slice = data->slices()->Get(s);
    const Dir wo = fb::slice_incident(slice->theta(), slice->phi()).wo;
    for (const fb::Leaf* leaf : *slice->leaves()) {
      const double bound = leaf->bound();
      if (!(bound > 0)) continue;
      ++tally->leaves;
      for (int k = 0; k < probes; ++k) {
        double u = rng.next_double(), v = rng.next_double();
        if (k % 4 == 3) {  // hug a side: u or v within 1e-6 of 0 or 1
          double& hugged = rng.next_double() < 0.5 ? u : v;
          hugged = rng.next_double() < 0.5 ? 1e-6 * rng.next_double() : 1 - 1e-6 * rng.next_double();
        }
        double px, py;
        fb::leaf_point(*leaf, u, v, &px, &py);
        if (px * px + py * py >= 1) continue;
        // A half slice's leaf bounds its mirror image too, where the runtime also samples.
        fb::at_point_and_mirror(slice->half(), px, py, [&](double x, double y) {
          ++tally->probes;
          const Dir wi = disk_to_direction(map, x, y);
          const double g = disk_function_value(map, wi, m.brdf().eval_luminance(wi, wo));
          if (!(g > bound)) return;
          ++tally->over;
          any = true;
          tally->worst = std::max(tally->worst, g / bound - 1);
          std::printf("  over: %s slice %u (θ %.4f°, φ %.4f°) point (%.9f, %.9f): g %.7g, bound %.7g (+%.3g %%)\n", entry.c_str(), s,
                      slice->theta() * 180 / kPi, slice->phi() * 180 / kPi, x, y, g, bound, 100 * (g / bound - 1));
        });
      }
    }
  }
  tally->materials_over += any;
}

// One model's campaign: its materials baked together, then probed. False if the bake failed.
bool run_model(const compiler::ModelTable& t, const Options& o, const std::string& dir, detail::Pcg32& rng, Tally* tally) {
  std::vector<std::string> entries;
  for (int i = 0; i < o.count; ++i)
    entries.push_back(with_random_settings(compiler::random_material_entry(t, t.id + "_" + std::to_string(i), rng, o.draw), rng));
  const std::string library = dir + "/" + t.id + ".json", baked = dir + "/" + t.id + ".brdfbake";
  {
    std::ofstream out(library);
    out << "{ \"materials\": [\n";
    for (std::size_t i = 0; i < entries.size(); ++i) out << "  " << entries[i] << (i + 1 < entries.size() ? ",\n" : "\n");
    out << "] }\n";
  }
  compiler::BakeOptions bake;
  bake.threads = o.threads;
  compiler::bake_library(compiler::load_material_library(library, {}), baked, bake);
  Library lib;
  std::string error;
  if (!lib.open(baked, &error)) {
    std::fprintf(stderr, "brdfbake_bound_campaign: %s\n", error.c_str());
    return false;
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Material* m = lib.find(t.id + "_" + std::to_string(i));
    if (m == nullptr) {
      std::fprintf(stderr, "brdfbake_bound_campaign: %s: no material %s_%zu\n", baked.c_str(), t.id.c_str(), i);
      return false;
    }
    probe_material(*m, entries[i], o.probes, rng, tally);
    ++tally->materials;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"brdfbake_bound_campaign: random materials baked, every leaf probed against its bound"};
  Options o;
  std::string band;
  app.add_option("--model", o.models, "model id (repeatable; default: every model but merl)");
  app.add_option("--count", o.count, "materials per model")->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "seed of the materials, settings and probes");
  app.add_option("--band", band, "NAME=LO:HI: parameter NAME (a Lafortune lobe field too) log-uniform in [LO, HI]");
  app.add_option("--probes", o.probes, "probes a leaf")->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "bake threads (default: all cores)");
  CLI11_PARSE(app, argc, argv);
  if (!band.empty()) {
    const auto eq = band.find('='), colon = band.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq) {
      std::fprintf(stderr, "brdfbake_bound_campaign: --band '%s' is not NAME=LO:HI\n", band.c_str());
      return 2;
    }
    o.draw.band = band.substr(0, eq);
    o.draw.band_lo = std::atof(band.substr(eq + 1, colon - eq - 1).c_str());
    o.draw.band_hi = std::atof(band.substr(colon + 1).c_str());
    if (!(o.draw.band_lo > 0 && o.draw.band_hi >= o.draw.band_lo)) {
      std::fprintf(stderr, "brdfbake_bound_campaign: --band needs 0 < LO <= HI\n");
      return 2;
    }
  }
  std::vector<const compiler::ModelTable*> tables;
  for (const auto& t : compiler::model_tables())
    if (o.models.empty() ? t.model != ModelId::merl : std::find(o.models.begin(), o.models.end(), t.id) != o.models.end())
      tables.push_back(&t);
  if (tables.empty()) {
    std::fprintf(stderr, "brdfbake_bound_campaign: no such model\n");
    return 2;
  }
  const std::string dir = (std::filesystem::temp_directory_path() / "brdfbake-campaign").string();
  std::filesystem::create_directories(dir);
  detail::Pcg32 rng(detail::mix64(o.seed));
  std::printf("%-18s %9s %9s %12s %7s %10s %10s\n", "model", "materials", "leaves", "probes", "over", "materials", "worst %");
  std::size_t total_over = 0;
  try {
    for (const compiler::ModelTable* t : tables) {
      Tally tally;
      if (!run_model(*t, o, dir, rng, &tally)) return 1;
      std::printf("%-18s %9zu %9zu %12zu %7zu %10zu %10.3g\n", t->id.c_str(), tally.materials, tally.leaves, tally.probes, tally.over,
                  tally.materials_over, 100 * tally.worst);
      std::fflush(stdout);
      total_over += tally.over;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_bound_campaign: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", total_over == 0 ? "no probe above its leaf's bound" : "PROBES ABOVE THEIR BOUNDS (listed above)");
  return total_over == 0 ? 0 : 3;
}
