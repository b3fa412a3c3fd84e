// Baking: every slice of every material built over a thread pool, then one file written.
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
};

inline constexpr double kSlowSliceFactor = 32;

// Bakes `materials` into `out_path` (written to a temporary file in the same folder, then
// renamed). Byte-identical output for any thread count. Throws InputError on bad input
// (f_r NaN/Inf/negative, ...) and std::runtime_error on I/O failure; no file is left then.
std::vector<MaterialBakeSummary> bake_library(const std::vector<MaterialSpec>& materials, const std::string& out_path,
                                              const BakeOptions& options);

}  // namespace brdfbake::compiler
