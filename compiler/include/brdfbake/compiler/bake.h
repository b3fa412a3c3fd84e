// Baking: every slice of every material built over a thread pool, then one file written;
// materials already baked identically are reused from earlier files.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::compiler {

struct BakeOptions {
  int threads = 0;  // 0: all hardware threads
  // Called from worker threads as slices finish (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  // Baked files to take materials from (incremental bake): a material whose bake key matches a
  // stored one (same name, same generator, same everything that decides its bytes) is copied,
  // not baked. A file that is missing is skipped; one that is damaged or of another version or
  // generator is skipped with a message through `warn`.
  std::vector<std::string> reuse_from;
  std::function<void(const std::string&)> warn;
  // The names of the whole library, when `materials` is a selection of it (--only, --scene,
  // --shard): what BakeReport::removed counts against. Empty: the materials baked.
  std::vector<std::string> library_names;
};

struct MaterialBakeSummary {
  std::string name;
  std::string model;
  int theta_slices = 0, phi_slices = 0;
  std::size_t nodes = 0, leaves = 0;
  std::size_t stored_bytes = 0, raw_bytes = 0;
  double mean_trials = 0, max_trials = 0;  // per-slice envelope / integral
  double albedo_min = 0, albedo_max = 0;
  double cpu_seconds = 0;                  // summed over the material's slices (one-core time)
  std::uint64_t evaluations = 0;
  std::uint32_t slices_over_n_max = 0;     // slices with a depth-limited leaf accepting < 1/n_max
  std::uint32_t slices_stored_black = 0;   // slices where 0 < g < 1e-30 everywhere, stored as albedo 0
  // Slices whose mean trials exceed kSlowSliceFactor · n_max: a lobe far too sharp for the
  // depth limit (HTSG with σ ≪ λ and τ ≫ λ: 10⁴ trials at depth 5), which `bake` warns of.
  std::uint32_t slow_slices = 0;
  int max_depth = 0;
  double n_max = 0;
  // Copied from a reuse_from file: only name, model, slices and bytes are set.
  bool reused = false;
};

struct BakeReport {
  std::vector<MaterialBakeSummary> materials;  // in the library's order
  std::size_t rebuilt = 0, reused = 0;
  // Materials of the first reuse_from file that the library no longer has.
  std::size_t removed = 0;
};

inline constexpr double kSlowSliceFactor = 32;

// Bakes `materials` into `out_path` (written to a temporary file in the same folder, then
// renamed). Byte-identical output for any thread count. Throws InputError on bad input
// (f_r NaN/Inf/negative, ...) and std::runtime_error on I/O failure; no file is left then.
BakeReport bake(const std::vector<MaterialSpec>& materials, const std::string& out_path, const BakeOptions& options);
// bake() without reuse, its summaries.
std::vector<MaterialBakeSummary> bake_library(const std::vector<MaterialSpec>& materials, const std::string& out_path,
                                              const BakeOptions& options);

// The share of `materials` that shard `index` of `count` bakes: the index-th of every `count`
// materials in name order, so shares differ by at most one and every material is in exactly
// one of them. Throws InputError unless 0 <= index < count.
std::vector<MaterialSpec> shard_of(const std::vector<MaterialSpec>& materials, int index, int count);

// Joins baked files (shards of one library) into `out_path`: the file one bake of all their
// materials gives, byte for byte, whatever the order of `inputs`. Throws InputError naming the
// file when one cannot be read, when two hold the same material, or when their format versions
// or generators differ.
void merge_baked_files(const std::vector<std::string>& inputs, const std::string& out_path);

}  // namespace brdfbake::compiler
