// Bake orchestration: materials reused where an earlier file holds them baked identically, one
// job per (material, slice) of the others, results in fixed slots, then the file.
#include "brdfbake/compiler/bake.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "brdfbake/runtime.h"
#include "output/baked_file_reader.h"
#include "output/baked_file_writer.h"
#include "brdfbake/random.h"
#include "tree/quadtree_builder.h"
#include "pipeline/thread_pool.h"

namespace brdfbake::compiler {
namespace {

// The sections of the reuse files, by name (an earlier file's first), and the names of the
// first file. Files of another version or generator offer nothing; unreadable ones are warned of.
struct ReusePool {
  std::map<std::string, MaterialSection> sections;
  std::set<std::string> first_file_names;
};

ReusePool load_reuse_pool(const BakeOptions& options) {
  ReusePool pool;
  for (std::size_t i = 0; i < options.reuse_from.size(); ++i) {
    const std::string& path = options.reuse_from[i];
    if (!std::filesystem::exists(path)) continue;
    StoredLibrary stored;
    try {
      stored = read_baked_file(path);
    } catch (const InputError& e) {
      if (options.warn) options.warn(std::string(e.what()) + "; nothing is reused from it");
      continue;
    }
    if (i == 0)
      for (const MaterialSection& s : stored.sections) pool.first_file_names.insert(s.name);
    if (stored.format_version != kFormatVersion || stored.generator != generator_id()) {
      if (options.warn) options.warn(path + ": made by " + stored.generator + ", not " + generator_id() + "; nothing is reused from it");
      continue;
    }
    for (MaterialSection& s : stored.sections) pool.sections.emplace(s.name, std::move(s));
  }
  return pool;
}

MaterialBakeSummary reused_summary(const MaterialSpec& spec, const MaterialSection& section) {
  MaterialBakeSummary s;
  s.name = spec.name;
  s.model = spec.model_name;
  s.theta_slices = spec.settings.theta_slices;
  s.phi_slices = spec.azimuths.count;
  s.stored_bytes = section.bytes.size();
  s.raw_bytes = section.raw_size;
  s.max_depth = spec.settings.max_depth;
  s.n_max = spec.settings.n_max;
  s.reused = true;
  return s;
}

// Bakes every slice of `materials` over the thread pool and appends their sections.
std::vector<MaterialBakeSummary> build_materials(const std::vector<MaterialSpec>& materials, const BakeOptions& options,
                                                 std::vector<MaterialSection>* sections);

}  // namespace

BakeReport bake(const std::vector<MaterialSpec>& all, const std::string& out_path, const BakeOptions& options) {
  ReusePool pool = load_reuse_pool(options);
  BakeReport report;
  std::vector<MaterialSection> sections;
  std::vector<MaterialSpec> to_bake;
  std::vector<std::size_t> baked_at;  // index in `all` of each material of to_bake
  report.materials.resize(all.size());
  for (std::size_t m = 0; m < all.size(); ++m) {
    const auto it = pool.sections.find(all[m].name);
    if (it != pool.sections.end() && it->second.key == bake_key(all[m])) {
      report.materials[m] = reused_summary(all[m], it->second);
      sections.push_back(std::move(it->second));
      pool.sections.erase(it);
    } else {
      to_bake.push_back(all[m]);
      baked_at.push_back(m);
    }
  }
  std::vector<MaterialBakeSummary> baked = build_materials(to_bake, options, &sections);
  for (std::size_t k = 0; k < baked.size(); ++k) report.materials[baked_at[k]] = std::move(baked[k]);
  report.rebuilt = to_bake.size();
  report.reused = all.size() - to_bake.size();
  std::set<std::string> library(options.library_names.begin(), options.library_names.end());
  if (library.empty())
    for (const MaterialSpec& m : all) library.insert(m.name);
  for (const std::string& name : pool.first_file_names) report.removed += library.count(name) == 0;
  write_library_file(out_path, std::move(sections));
  return report;
}

std::vector<MaterialBakeSummary> bake_library(const std::vector<MaterialSpec>& materials, const std::string& out_path,
                                              const BakeOptions& options) {
  BakeOptions fresh = options;
  fresh.reuse_from.clear();
  return bake(materials, out_path, fresh).materials;
}

namespace {

std::vector<MaterialBakeSummary> build_materials(const std::vector<MaterialSpec>& materials, const BakeOptions& options,
                                                 std::vector<MaterialSection>* sections) {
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
    sections->push_back(serialize_material(spec, slices, s.evaluations));
    s.stored_bytes = sections->back().bytes.size();
    s.raw_bytes = sections->back().raw_size;
    summaries.push_back(s);
    cursor += count;
  }
  return summaries;
}

}  // namespace

std::vector<MaterialSpec> shard_of(const std::vector<MaterialSpec>& materials, int index, int count) {
  if (count < 1 || index < 0 || index >= count)
    throw InputError("--shard " + std::to_string(index) + "/" + std::to_string(count) + ": needs 0 <= I < N");
  std::vector<const MaterialSpec*> by_name;
  for (const MaterialSpec& m : materials) by_name.push_back(&m);
  std::sort(by_name.begin(), by_name.end(), [](const MaterialSpec* a, const MaterialSpec* b) { return a->name < b->name; });
  std::vector<MaterialSpec> share;
  for (std::size_t k = std::size_t(index); k < by_name.size(); k += std::size_t(count)) share.push_back(*by_name[k]);
  return share;
}

void merge_baked_files(const std::vector<std::string>& inputs, const std::string& out_path) {
  std::vector<MaterialSection> sections;
  std::map<std::string, std::string> source;  // material name → the input holding it
  std::string version_from, generator;
  std::uint32_t version = 0;
  for (const std::string& path : inputs) {
    StoredLibrary stored = read_baked_file(path);
    if (version_from.empty()) {
      version_from = path, version = stored.format_version, generator = stored.generator;
    } else if (stored.format_version != version || stored.generator != generator) {
      throw InputError(path + ": format version " + std::to_string(stored.format_version) + " of " + stored.generator +
                       ", but " + version_from + " is format version " + std::to_string(version) + " of " + generator);
    }
    for (MaterialSection& s : stored.sections) {
      const auto [it, fresh] = source.emplace(s.name, path);
      if (!fresh) throw InputError(path + ": material '" + s.name + "' is also in " + it->second);
      sections.push_back(std::move(s));
    }
  }
  if (version != kFormatVersion || generator != generator_id())
    throw InputError(version_from + ": format version " + std::to_string(version) + " of " + generator + ", but this brdfbake writes " +
                     std::to_string(kFormatVersion) + " as " + generator_id());
  write_library_file(out_path, std::move(sections));
}

}  // namespace brdfbake::compiler
