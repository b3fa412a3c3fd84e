// Bake orchestration: one job per (material, slice), results in fixed slots, then the file.
#include "brdfbake/compiler/bake.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>

#include "output/baked_file_writer.h"
#include "brdfbake/random.h"
#include "tree/quadtree_builder.h"
#include "pipeline/thread_pool.h"

namespace brdfbake::compiler {

std::vector<MaterialBakeSummary> bake_library(const std::vector<MaterialSpec>& materials, const std::string& out_path,
                                              const BakeOptions& options) {
  // At normal incidence (θ = 0) wo is the normal whatever the azimuth, so an anisotropic
  // material's slices there are one slice: built once (`copy_of` names the job that builds it),
  // stored for each azimuth.
  constexpr std::size_t kBuilt = ~std::size_t(0);
  struct Job {
    std::size_t material;
    int theta_index, phi_index;
    std::size_t copy_of = kBuilt;
  };
  std::vector<Job> jobs;
  std::vector<BrdfModel> brdfs;
  std::vector<std::uint64_t> seeds;  // per material, from its content: probes are reproducible
  for (std::size_t m = 0; m < materials.size(); ++m) {
    brdfs.push_back(make_brdf(materials[m]));
    seeds.push_back(content_hash(materials[m]));
    for (int t = 0; t < materials[m].settings.theta_slices; ++t) {
      const std::size_t first = jobs.size();
      for (int p = 0; p < materials[m].azimuths.count; ++p) jobs.push_back({m, t, p, t == 0 && p > 0 ? first : kBuilt});
    }
  }
  std::vector<BuiltSlice> built(jobs.size());
  std::vector<double> seconds(jobs.size());
  std::vector<std::size_t> to_build;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].copy_of == kBuilt) to_build.push_back(i);
  std::atomic<std::size_t> done{0};
  parallel_for(to_build.size(), options.threads, [&](std::size_t k) {
    const std::size_t i = to_build[k];
    const Job& job = jobs[i];
    const MaterialSpec& spec = materials[job.material];
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t seed = detail::mix64(seeds[job.material] ^ (std::uint64_t(job.theta_index) << 32) ^ job.phi_index);
    built[i] = build_slice(brdfs[job.material], slice_theta(job.theta_index, spec.settings.theta_slices),
                           static_cast<float>(spec.azimuths.azimuth(job.phi_index)), spec.disk_map, spec.settings, seed,
                           spec.label + " slice " + std::to_string(job.theta_index * spec.azimuths.count + job.phi_index));
    seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress) options.progress(++done, to_build.size());
  });

  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].copy_of == kBuilt) continue;
    const MaterialSpec& spec = materials[jobs[i].material];
    built[i] = built[jobs[i].copy_of];
    built[i].phi = static_cast<float>(spec.azimuths.azimuth(jobs[i].phi_index));
    built[i].evaluations = 0;  // none of its own
  }

  std::vector<MaterialSection> sections;
  std::vector<MaterialBakeSummary> summaries;
  std::size_t cursor = 0;
  for (const MaterialSpec& spec : materials) {
    const std::size_t count = std::size_t(spec.settings.theta_slices) * spec.azimuths.count;
    std::vector<BuiltSlice> slices(std::make_move_iterator(built.begin() + cursor), std::make_move_iterator(built.begin() + cursor + count));
    MaterialBakeSummary s;
    s.name = spec.name;
    s.model = spec.model_name;
    s.theta_slices = spec.settings.theta_slices;
    s.phi_slices = spec.azimuths.count;
    s.albedo_min = std::numeric_limits<double>::infinity();
    s.albedo_max = 0;
    s.max_depth = spec.settings.max_depth;
    s.n_max = spec.settings.n_max;
    for (std::size_t k = 0; k < count; ++k) {
      const BuiltSlice& b = slices[k];
      s.nodes += b.nodes.size();
      s.leaves += b.leaves.size();
      s.evaluations += b.evaluations;
      s.cpu_seconds += seconds[cursor + k];
      const double trials = b.integral > 0 ? b.envelope / b.integral : 0;
      s.mean_trials += trials / double(count);
      s.max_trials = std::max(s.max_trials, trials);
      s.albedo_min = std::min(s.albedo_min, b.integral);
      s.albedo_max = std::max(s.albedo_max, b.integral);
      s.slices_over_n_max += b.leaves_over_n_max > 0;
      s.slices_stored_black += b.below_least_peak;
      s.slow_slices += trials > kSlowSliceFactor * s.n_max;
    }
    sections.push_back(serialize_material(spec, slices, s.evaluations));
    s.stored_bytes = sections.back().bytes.size();
    s.raw_bytes = sections.back().raw_size;
    summaries.push_back(s);
    cursor += count;
  }
  write_library_file(out_path, std::move(sections));
  return summaries;
}

}  // namespace brdfbake::compiler
