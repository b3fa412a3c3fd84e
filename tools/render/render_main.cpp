// brdfbake_render: the test renderer (issue 30). Renders a scene of a baked library's materials
// with one sampler on every object, BRDF sampling only (path_tracer.h), to PNG and EXR; given a
// reference EXR, prints and appends to a CSV the mean relative error per object and over all
// objects (image.h), with the samples a pixel and the seconds they took. A row's model is the
// object's model, "model/material" where the scene holds that model twice, "all" for the lot.
// Usage: brdfbake_render LIBRARY.brdfbake [--scene spheres|jars] [--materials A,B,...]
//          [--sampler rejection|one-eval|uniform|cosine|lobe-sphere|lobe-hemisphere|own|tabulated|
//                     piecewise-linear|adaptive-cdf|factored]
//          [--samples N | --seconds S] [--width W] [--height H] [--threads T] [--bounces B]
//          [--seed K] [--png F] [--exr F] [--exposure E] [--reference REF.exr] [--csv F] [--label L]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "brdfbake/compiler/model_catalogue.h"
#include "path_tracer.h"

using namespace brdfbake;

namespace {

const std::vector<std::string> kSamplers = {"rejection", "one-eval", "uniform", "cosine", "lobe-sphere", "lobe-hemisphere", "own",
                                           "tabulated", "piecewise-linear", "adaptive-cdf", "factored"};

std::string model_name(ModelId id) {
  for (const compiler::ModelTable& t : compiler::model_tables())
    if (t.model == id) return t.id;
  return "?";
}

// The CSV's name of a sampler: brdfbake's modes prefixed, the peers by their key.
std::string csv_name(const std::string& key) { return key == "rejection" || key == "one-eval" ? "brdfbake-" + key : key; }

std::unique_ptr<render::SurfaceSampler> make_sampler(const std::string& key, const Library& library, std::size_t index, std::string* shown) {
  const Material& m = library.material(index);
  if (key == "rejection" || key == "one-eval") {
    *shown = "brdfbake " + key;
    return render::material_sampler(m);
  }
  if (key == "tabulated" || key == "piecewise-linear" || key == "adaptive-cdf" || key == "factored") {
    if (m.brdf().anisotropic()) throw std::runtime_error(std::string(m.name()) + ": the " + key + " peer is for isotropic materials");
    // The two grids take the memory the material's section takes in the file.
    const std::size_t bytes = library.stored_section_size(index);
    auto p = key == "tabulated" ? peers::tabulated_cdf(m, bytes) : key == "piecewise-linear" ? peers::piecewise_linear(m, bytes)
           : key == "adaptive-cdf" ? peers::adaptive_cdf(m) : peers::factored(m);
    *shown = p->name();
    return render::peer_sampler(std::move(p));
  }
  const std::map<std::string, std::string> generic = {
      {"uniform", "uniform"}, {"cosine", "cosine"}, {"lobe-sphere", "cosine lobe (sphere)"}, {"lobe-hemisphere", "cosine lobe (hemisphere)"}};
  for (auto& p : peers::peers_for(m)) {
    const bool own = key == "own" && generic.end() == std::find_if(generic.begin(), generic.end(), [&](const auto& g) { return g.second == p->name(); });
    if (own || (generic.count(key) && generic.at(key) == p->name())) {
      *shown = p->name();
      return render::peer_sampler(std::move(p));
    }
  }
  throw std::runtime_error(std::string(m.name()) + " (" + model_name(m.model()) + ") has no sampler of its own");
}

void append_csv(const std::string& path, const std::vector<std::string>& rows) {
  const bool fresh = !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (fresh) out << "sampler,model,scene,samples,seconds,mean_rel_error\n";
  for (const std::string& r : rows) out << r << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  std::string baked, scene_kind = "spheres", label, sampler = "rejection", choice = "nearest", png, exr, reference, csv;
  std::vector<std::string> names;
  render::RenderSettings settings;
  double exposure = 0;
  bool quiet = false;
  CLI::App app{"brdfbake's test renderer: BRDF sampling only, one sampler on every object"};
  app.add_option("library", baked, "Baked library (.brdfbake)")->required()->check(CLI::ExistingFile);
  app.add_option("--scene", scene_kind, "spheres (a grid) or jars (a row of capped cylinders)")->check(CLI::IsMember({"spheres", "jars"}));
  app.add_option("--label", label, "The scene's name in the CSV (default: the scene)");
  app.add_option("--materials", names, "Materials, one an object (default: every material)")->delimiter(',');
  app.add_option("--sampler", sampler, "The sampler of every object")->check(CLI::IsMember(kSamplers));
  app.add_option("--slice-choice", choice, "brdfbake's slice choice")->check(CLI::IsMember({"nearest", "blend"}));
  app.add_option("--samples", settings.samples, "Samples a pixel")->check(CLI::PositiveNumber);
  app.add_option("--seconds", settings.seconds, "Render for this long instead (passes of one sample a pixel)")->check(CLI::PositiveNumber);
  app.add_option("--width", settings.width, "Image width")->check(CLI::Range(1, 16384));
  app.add_option("--height", settings.height, "Image height")->check(CLI::Range(1, 16384));
  app.add_option("--threads", settings.threads, "Threads (default: every core)")->check(CLI::NonNegativeNumber);
  app.add_option("--bounces", settings.bounces, "Hits a path may scatter at")->check(CLI::Range(1, 64));
  app.add_option("--seed", settings.seed, "Seed of the pixels' generators");
  app.add_option("--png", png, "Tone-mapped PNG output");
  app.add_option("--exr", exr, "Float EXR output");
  app.add_option("--exposure", exposure, "PNG exposure, stops");
  app.add_option("--reference", reference, "Reference EXR: print the mean relative error")->check(CLI::ExistingFile);
  app.add_option("--csv", csv, "Append sampler,model,scene,samples,seconds,mean_rel_error rows (needs --reference)");
  app.add_flag("--quiet", quiet, "No progress lines");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!csv.empty() && reference.empty()) throw std::runtime_error("--csv needs --reference");
    OpenOptions options;
    options.sampler = sampler == "one-eval" ? SliceSampler::one_evaluation : SliceSampler::rejection;
    options.slice_choice = choice == "blend" ? SliceChoice::blend : SliceChoice::nearest;
    options.materials = names;
    Library library;
    std::string error;
    if (!library.open(baked, &error, options)) throw std::runtime_error(error);
    std::vector<std::size_t> order;  // object i's material, in the order the names were given
    for (std::size_t i = 0; i < library.size(); ++i) order.push_back(i);
    if (!names.empty()) {
      order.clear();
      for (const std::string& n : names)
        for (std::size_t i = 0; i < library.size(); ++i)
          if (library.material(i).name() == n) order.push_back(i);
    }
    const render::Scene scene = render::make_scene(scene_kind, int(order.size()));
    std::vector<std::unique_ptr<render::SurfaceSampler>> owned;
    std::vector<const render::SurfaceSampler*> samplers;
    std::string shown;
    for (std::size_t i : order) samplers.push_back((owned.push_back(make_sampler(sampler, library, i, &shown)), owned.back().get()));
    auto last = std::chrono::steady_clock::now();
    if (!quiet)
      settings.progress = [&](double done) {
        const auto now = std::chrono::steady_clock::now();
        if (done < 1 && now - last < std::chrono::seconds(5)) return;
        last = now;
        std::fprintf(stderr, "  %s %s: %3.0f %%\n", scene_kind.c_str(), sampler.c_str(), 100 * done);
      };
    const render::RenderResult r = render::render(scene, samplers, settings);
    if (!png.empty()) render::write_png(png, r.image, exposure);
    if (!exr.empty()) render::write_exr(exr, r.image);
    std::printf("%s, %s: %d samples a pixel in %.3f s\n", scene_kind.c_str(), sampler.c_str(), r.samples, r.seconds);
    if (!reference.empty()) {
      const render::Image ref = render::read_exr(reference);
      std::vector<std::string> rows;
      auto row = [&](const std::string& model, double e) {
        std::printf("  %-24s %-18s mean relative error %.4f %%\n", model.c_str(), sampler.c_str(), 100 * e);
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%.6f,%.6g", csv_name(sampler).c_str(), model.c_str(),
                      (label.empty() ? scene_kind : label).c_str(), r.samples, r.seconds, e);
        rows.push_back(buf);
      };
      std::vector<int> any(r.object_of_pixel.size());
      for (std::size_t p = 0; p < any.size(); ++p) any[p] = r.object_of_pixel[p] >= 0 ? 0 : -1;
      // An object's row names its model, and its material too where the scene has that model twice.
      std::map<ModelId, int> uses;
      for (std::size_t i : order) ++uses[library.material(i).model()];
      for (std::size_t o = 0; o < order.size(); ++o) {
        const Material& m = library.material(order[o]);
        const std::string object = model_name(m.model()) + (uses[m.model()] > 1 ? "/" + std::string(m.name()) : "");
        row(object, render::mean_relative_error(r.image, ref, r.object_of_pixel, int(o)));
      }
      if (order.size() > 1) row("all", render::mean_relative_error(r.image, ref, any, 0));
      if (!csv.empty()) append_csv(csv, rows);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
