// brdfbake: bake material libraries into importance-sampling files, inspect them, sample them.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "brdfbake/compiler/material_library.h"
#include "commands.h"

int main(int argc, char** argv) {
  using namespace brdfbake::cli;
#if defined(__GLIBC__)
  // A fixed mmap threshold: glibc raises it after each large block freed, so the next measured
  // table and section buffers came from the heap and fragmented it, and a bake's peak grew with
  // the number of measured materials (docs/design.md, "A bake holds the materials in flight").
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  auto log = spdlog::stderr_color_mt("brdfbake");
  spdlog::set_default_logger(log);
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{"brdfbake: bake BRDFs into quadtrees that sample f_r·cos exactly, and use them"};
  app.require_subcommand(1);

  BakeArgs bake;
  auto* b = app.add_subcommand("bake", "Bake a material library (JSON) into one file");
  b->add_option("library", bake.library, "Material library (JSON)")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", bake.output, "Baked file to write")->required();
  b->add_option("--threads", bake.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  b->add_option("--slices", bake.overrides.theta_slices, "Incident elevations per material (overrides the library)")->check(CLI::Range(1, 1024));
  b->add_option("--phi-slices", bake.overrides.phi_slices, "Incident azimuths for anisotropic materials")->check(CLI::Range(1, 256));
  b->add_option("--max-depth", bake.overrides.max_depth, "Quadtree depth limit")->check(CLI::Range(0, 8));
  b->add_option("--disk-map", bake.overrides.disk_map, "Disk parameterisation: equal_area (default) or projected (the paper's)")
      ->check(CLI::IsMember({"projected", "equal_area"}));
  b->add_option("--measured-precision", bake.overrides.measured_precision, "Measured tables as float (default) or half (IEEE binary16)")
      ->check(CLI::IsMember({"float", "half"}));
  // CLI::Range lets NaN through (every comparison with it is false); the library's rule does not.
  const CLI::Validator n_max_range(
      [](std::string& v) {
        double x = 0;
        return CLI::detail::lexical_cast(v, x) && brdfbake::compiler::valid_n_max(x) ? std::string() : "must be in (1, 1000]";
      },
      "(1, 1000]");
  b->add_option("--n-max", bake.overrides.n_max, "Split while n_max * I / V < 1 (mean trials bound)")->check(n_max_range);
  auto* reuse = b->add_option("--reuse", bake.reuse, "Take unchanged materials from this baked file (default: the existing output)");
  b->add_flag("--no-reuse", bake.no_reuse, "Rebuild every material")->excludes(reuse);
  b->add_option("--only", bake.only, "Bake just these materials (NAME[,NAME...])")->delimiter(',');
  b->add_option("--scene", bake.scene, "Bake just the materials this file names (a JSON array, or one name a line)");
  b->add_option("--shard", bake.shard, "Bake share I of N (I/N, 0 <= I < N); brdfbake merge joins the shares");
  b->add_option("--depfile", bake.depfile, "Write the output's dependencies as a Make-style depfile");

  MergeArgs merge;
  auto* mg = app.add_subcommand("merge", "Join baked shards into the file one bake of them all gives");
  mg->add_option("inputs", merge.inputs, "Baked files (shards)")->required();
  mg->add_option("-o,--output", merge.output, "Baked file to write")->required();

  DiffArgs diff;
  auto* df = app.add_subcommand("diff", "Compare two baked files: exit 0 same, 1 different, 2 on error");
  df->add_option("a", diff.a, "Baked file A (old)")->required();
  df->add_option("b", diff.b, "Baked file B (new)")->required();
  df->add_flag("--json", diff.json, "Print one JSON object instead of a table");

  VerifyArgs verify;
  auto* vf = app.add_subcommand("verify", "Check a whole baked file: exit 0 when sound, 1 with the error");
  vf->add_option("file", verify.file, "Baked file")->required();

  InspectArgs inspect;
  auto* i = app.add_subcommand("inspect", "Describe a baked file, per material");
  i->add_option("file", inspect.file, "Baked file")->required();
  i->add_flag("--json", inspect.json, "Print JSON instead of a table");

  SampleArgs sample;
  auto* s = app.add_subcommand("sample", "Print samples (CSV: x,y,z,pdf,weight) for one incident direction");
  s->add_option("file", sample.file, "Baked file")->required();
  s->add_option("--material", sample.material, "Material name")->required();
  s->add_option("--theta", sample.theta_deg, "Incident elevation in degrees, [0, 90)")->required();
  s->add_option("--phi", sample.phi_deg, "Incident azimuth in degrees");
  // Unsigned options would otherwise take "-1" as 2^64 − 1.
  const CLI::Validator not_negative([](std::string& v) { return v.rfind('-', 0) == 0 ? std::string("must not be negative") : std::string(); },
                                    "NON-NEGATIVE");
  s->add_option("--count", sample.count, "Number of samples")->required()->check(not_negative);
  s->add_option("--seed", sample.seed, "Random seed (same seed, same rows)")->check(not_negative);
  s->add_flag("--blend", sample.blend, "Serve a direction between slices by the blend of its neighbours (default: the nearest slice)");

  bool markdown = false;
  auto* models = app.add_subcommand("models", "List the models, their parameters, defaults and valid ranges");
  models->add_flag("--markdown", markdown, "Print README.md's model table (Markdown) instead");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return *df && status != 0 ? 2 : status;  // diff's trouble status, as diff(1)
  }
  try {
    if (*b) return run_bake(bake);
    if (*mg) return run_merge(merge);
    if (*vf) return run_verify(verify);
    if (*df) return run_diff(diff);
    if (*i) return run_inspect(inspect);
    if (*s) return run_sample(sample);
    if (*models) return markdown ? run_models_markdown() : run_models();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake: error: %s\n", e.what());
    return *df ? 2 : 1;  // diff's trouble status, as diff(1)
  }
  return 1;
}
