// Bake orchestration: materials reused where an earlier file holds them baked identically, one
// job per (material, slice) of the others, results in fixed slots, then the file.
#include "brdfbake/compiler/bake.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "brdfbake/runtime.h"
#include "output/baked_file_reader.h"
#include "output/baked_file_writer.h"
#include "output/section_store.h"
#include "brdfbake/random.h"
#include "tree/quadtree_builder.h"
#include "pipeline/thread_pool.h"

namespace brdfbake::compiler {
namespace {

// The sections of the reuse files, by name (an earlier file's first), their measured tables,
// the files that hold them, and the names of the first file. Files of another version or
// generator offer nothing; unreadable ones are warned of.
struct ReusePool {
  std::map<std::string, MaterialSection> sections;
  std::vector<TableSection> tables;
  std::vector<std::unique_ptr<StoredFile>> files;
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
    for (TableSection& t : stored.tables) pool.tables.push_back(std::move(t));
    pool.files.push_back(std::move(stored.file));
  }
  return pool;
}

MaterialBakeSummary reused_summary(const MaterialSpec& spec, const MaterialSection& section) {
  MaterialBakeSummary s;
  s.name = spec.name;
  s.model = spec.model_name;
  s.theta_slices = spec.settings.theta_slices;
  s.phi_slices = spec.azimuths.count;
  s.stored_bytes = section.size;
  s.raw_bytes = section.raw_size;
  s.max_depth = spec.settings.max_depth;
  s.n_max = spec.settings.n_max;
  s.reused = true;
  return s;
}

// Bakes every slice of `materials` over the thread pool and appends their sections and the
// measured tables they name (each once), each parked in `spill` as it finishes.
std::vector<MaterialBakeSummary> build_materials(const std::vector<const MaterialSpec*>& materials, const BakeOptions& options,
                                                 SectionSpill* spill, std::vector<MaterialSection>* sections,
                                                 std::vector<TableSection>* tables);

}  // namespace

BakeReport bake(const std::vector<MaterialSpec>& all, const std::string& out_path, const BakeOptions& options) {
  ReusePool pool = load_reuse_pool(options);
  BakeReport report;
  std::vector<MaterialSection> sections;
  std::vector<const MaterialSpec*> to_bake;
  std::vector<std::size_t> baked_at;  // index in `all` of each material of to_bake
  report.materials.resize(all.size());
  for (std::size_t m = 0; m < all.size(); ++m) {
    const auto it = pool.sections.find(all[m].name);
    if (it != pool.sections.end() && it->second.key == bake_key(all[m])) {
      report.materials[m] = reused_summary(all[m], it->second);
      sections.push_back(std::move(it->second));
      pool.sections.erase(it);
    } else {
      to_bake.push_back(&all[m]);
      baked_at.push_back(m);
    }
  }
  SectionSpill spill(out_path);
  std::vector<TableSection> tables;
  std::vector<MaterialBakeSummary> baked = build_materials(to_bake, options, &spill, &sections, &tables);
  for (std::size_t k = 0; k < baked.size(); ++k) report.materials[baked_at[k]] = std::move(baked[k]);
  report.rebuilt = to_bake.size();
  report.reused = all.size() - to_bake.size();
  std::set<std::string> library(options.library_names.begin(), options.library_names.end());
  if (library.empty())
    for (const MaterialSpec& m : all) library.insert(m.name);
  for (const std::string& name : pool.first_file_names) report.removed += library.count(name) == 0;
  // A reused material's table is in the file it came from, if no material baked now made it.
  for (TableSection& t : pool.tables) tables.push_back(std::move(t));
  write_library_file(out_path, std::move(sections), std::move(tables));
  return report;
}

std::vector<MaterialBakeSummary> bake_library(const std::vector<MaterialSpec>& materials, const std::string& out_path,
                                              const BakeOptions& options) {
  BakeOptions fresh = options;
  fresh.reuse_from.clear();
  return bake(materials, out_path, fresh).materials;
}

namespace {

// One material in flight: it exists only from its first slice's job to its last (which
// serialises it), and so do its evaluator, measured table and slices; so a bake holds the
// trees of the few materials the threads are working on, not of the whole library.
// The measured tables of a bake, each serialised once, by the first material to finish with it.
struct TableWork {
  std::mutex mutex;
  std::set<TableKey> claimed;
  std::vector<TableSection> made;
};

struct MaterialWork {
  explicit MaterialWork(std::size_t slice_count) : remaining(slice_count) {}
  std::mutex mutex;                         // guards the creation of brdf, measured and slices
  std::vector<float> measured;              // merl: the table, read again (load_measured_table)
  std::unique_ptr<BrdfModel> brdf;
  std::uint64_t seed = 0;                   // content_hash(spec): the probes' seed, hashed once
  std::vector<BuiltSlice> slices;           // theta-major, theta_slices × azimuths
  std::vector<double> seconds;
  std::atomic<std::size_t> remaining;       // slices still to build
};

// Slices a material builds: every (θ, φ) but the φ > 0 copies of θ = 0, where wo is the normal
// whatever its azimuth (one slice, stored for each azimuth).
std::size_t built_slice_count(const MaterialSpec& spec) {
  return std::size_t(spec.settings.theta_slices - 1) * spec.azimuths.count + 1;
}

MaterialBakeSummary summarize(const MaterialSpec& spec, const std::vector<BuiltSlice>& slices, const std::vector<double>& seconds) {
  MaterialBakeSummary s;
  s.name = spec.name;
  s.model = spec.model_name;
  s.theta_slices = spec.settings.theta_slices;
  s.phi_slices = spec.azimuths.count;
  s.albedo_min = std::numeric_limits<double>::infinity();
  s.albedo_max = 0;
  s.max_depth = spec.settings.max_depth;
  s.n_max = spec.settings.n_max;
  const std::size_t count = slices.size();
  for (std::size_t k = 0; k < count; ++k) {
    const BuiltSlice& b = slices[k];
    s.nodes += b.nodes.size();
    s.leaves += b.leaves.size();
    s.evaluations += b.evaluations;
    s.cpu_seconds += seconds[k];
    const double trials = b.integral > 0 ? b.envelope / b.integral : 0;
    s.mean_trials += trials / double(count);
    s.max_trials = std::max(s.max_trials, trials);
    s.albedo_min = std::min(s.albedo_min, b.integral);
    s.albedo_max = std::max(s.albedo_max, b.integral);
    s.slices_over_n_max += b.leaves_over_n_max > 0;
    s.slices_stored_black += b.below_least_peak;
    s.slow_slices += trials > kSlowSliceFactor * s.n_max;
  }
  return s;
}

// Serialises spec's measured table and parks it in the spill, unless another material claimed it.
void finish_table(const MaterialSpec& spec, const std::vector<float>& measured, SectionSpill* spill, TableWork* tables) {
  const TableKey key{spec.measured_digest, spec.measured_half};
  {
    std::lock_guard<std::mutex> lock(tables->mutex);
    if (!tables->claimed.insert(key).second) return;
  }
  TableSection table = serialize_table(spec, measured);
  spill->park(&table);
  std::lock_guard<std::mutex> lock(tables->mutex);
  tables->made.push_back(std::move(table));
}

// The last slice of `spec` is built: copies the normal-incidence slice to every azimuth,
// serialises the material (and its table), parks its section in the spill and gives its summary.
MaterialBakeSummary finish_material(const MaterialSpec& spec, SectionSpill* spill, MaterialWork* w, MaterialSection* section,
                                    TableWork* tables) {
  for (int p = 1; p < spec.azimuths.count; ++p) {
    BuiltSlice& copy = w->slices[std::size_t(p)];
    copy = w->slices[0];
    copy.phi = static_cast<float>(spec.azimuths.azimuth(p));
    copy.evaluations = 0;  // none of its own
  }
  MaterialBakeSummary summary = summarize(spec, w->slices, w->seconds);
  const std::vector<float>& measured = spec.measured_rgb.empty() ? w->measured : spec.measured_rgb;
  *section = serialize_material(spec, w->slices, summary.evaluations);
  if (section->table) finish_table(spec, measured, spill, tables);
  summary.stored_bytes = section->bytes.size();
  summary.raw_bytes = section->raw_size;
  spill->park(section);
  return summary;
}

// Material m's work, made at its first slice's job.
MaterialWork& work_of(std::vector<std::unique_ptr<MaterialWork>>* work, std::mutex* mutex, std::size_t m, const MaterialSpec& spec) {
  MaterialWork* w;
  {
    std::lock_guard<std::mutex> lock(*mutex);
    if (!(*work)[m]) (*work)[m] = std::make_unique<MaterialWork>(built_slice_count(spec));
    w = (*work)[m].get();
  }
  std::lock_guard<std::mutex> lock(w->mutex);
  if (!w->brdf) {
    if (spec.measured_rgb.empty()) w->measured = load_measured_table(spec);
    w->brdf = std::make_unique<BrdfModel>(make_brdf(spec, spec.measured_rgb.empty() ? w->measured : spec.measured_rgb));
    w->seed = content_hash(spec);
    w->slices.resize(std::size_t(spec.settings.theta_slices) * spec.azimuths.count);
    w->seconds.assign(w->slices.size(), 0.0);
  }
  return *w;
}

std::vector<MaterialBakeSummary> build_materials(const std::vector<const MaterialSpec*>& materials, const BakeOptions& options,
                                                 SectionSpill* spill, std::vector<MaterialSection>* sections,
                                                 std::vector<TableSection>* tables) {
  // Job k is a built slice; first_job[m] is material m's first (jobs run in index order, so
  // materials finish nearly in order and few are in flight at once).
  std::vector<std::size_t> first_job(materials.size() + 1, 0);
  for (std::size_t m = 0; m < materials.size(); ++m) first_job[m + 1] = first_job[m] + built_slice_count(*materials[m]);
  std::vector<std::unique_ptr<MaterialWork>> work(materials.size());  // null but in flight
  std::mutex work_mutex;
  std::vector<MaterialBakeSummary> summaries(materials.size());
  std::vector<MaterialSection> finished(materials.size());
  std::atomic<std::size_t> done{0};
  TableWork table_work;
  const std::size_t total = first_job.back();
  parallel_for(total, options.threads, [&](std::size_t k) {
    const std::size_t m = std::size_t(std::upper_bound(first_job.begin(), first_job.end(), k) - first_job.begin()) - 1;
    const MaterialSpec& spec = *materials[m];
    MaterialWork& w = work_of(&work, &work_mutex, m, spec);
    // Built slice j of the material: θ 0 once (j = 0), then every azimuth of θ ≥ 1.
    const std::size_t j = k - first_job[m];
    const int theta_index = j == 0 ? 0 : 1 + int((j - 1) / std::size_t(spec.azimuths.count));
    const int phi_index = j == 0 ? 0 : int((j - 1) % std::size_t(spec.azimuths.count));
    const std::size_t slot = std::size_t(theta_index) * spec.azimuths.count + phi_index;
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t seed = detail::mix64(w.seed ^ (std::uint64_t(theta_index) << 32) ^ phi_index);
    w.slices[slot] = build_slice(*w.brdf, slice_theta(theta_index, spec.settings.theta_slices),
                                 static_cast<float>(spec.azimuths.azimuth(phi_index)), spec.disk_map, spec.settings, seed,
                                 spec.label + " slice " + std::to_string(slot));
    w.seconds[slot] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (w.remaining.fetch_sub(1) == 1) {  // the last slice: every other write to w happened before
      summaries[m] = finish_material(spec, spill, &w, &finished[m], &table_work);
      std::lock_guard<std::mutex> lock(work_mutex);
      work[m].reset();
    }
    if (options.progress) options.progress(++done, total);
  });
  for (MaterialSection& s : finished) sections->push_back(std::move(s));
  for (TableSection& t : table_work.made) tables->push_back(std::move(t));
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
  std::vector<TableSection> tables;  // every input's: the writer keeps each once
  std::vector<std::unique_ptr<StoredFile>> files;  // where the sections are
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
    for (TableSection& t : stored.tables) tables.push_back(std::move(t));
    files.push_back(std::move(stored.file));
  }
  if (version != kFormatVersion || generator != generator_id())
    throw InputError(version_from + ": format version " + std::to_string(version) + " of " + generator + ", but this brdfbake writes " +
                     std::to_string(kFormatVersion) + " as " + generator_id());
  write_library_file(out_path, std::move(sections), std::move(tables));
}

}  // namespace brdfbake::compiler
