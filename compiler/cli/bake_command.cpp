#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/runtime.h"
#include "commands.h"
#include "json_text.h"

namespace brdfbake::cli {

std::string timings_path(const std::string& baked_file) { return baked_file + ".timings.json"; }

namespace {

// A progress line: redrawn in place on a terminal, a log line every quarter otherwise.
class Progress {
 public:
  void operator()(std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_) {
      const auto now = std::chrono::steady_clock::now();
      if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
      last_ = now;
      std::fprintf(stderr, "\rbaking: %zu / %zu slices (%3.0f%%)%s", done, total, 100.0 * done / total, done == total ? "\n" : "");
    } else if (done * 4 / total != reported_) {
      reported_ = done * 4 / total;
      spdlog::info("baking: {} / {} slices ({:.0f}%)", done, total, 100.0 * done / total);
    }
  }

 private:
  std::mutex mutex_;
  bool tty_ = ::isatty(STDERR_FILENO) != 0;
  std::chrono::steady_clock::time_point last_{};
  std::size_t reported_ = 0;
};

// A lobe too sharp for the depth limit leaves slices needing far more trials than n_max. Where
// a slice needs T trials a sample on average, a sample gives up after kMaxTrials with probability
// (1 − 1/T)^kMaxTrials ≈ exp(−kMaxTrials / T): said when it is not negligible.
void warn_of_slow_slices(const compiler::MaterialBakeSummary& s) {
  const double give_up = std::exp(-Material::kMaxTrials / s.max_trials);
  const std::string loss = give_up > 1e-9 ? fmt::format(", and about {:.2g} % of the samples its worst slice serves give up "
                                                       "(SampleStatus::too_many_trials)", 100 * give_up)
                                          : "";
  spdlog::warn("{}: {} of {} slices need more than {:g} rejection trials a sample (up to {:.0f}; n_max {:g}): its lobe is "
               "too sharp for max_depth {}{}. A larger --max-depth (up to 8) lowers the trials",
               s.name, s.slow_slices, s.theta_slices * s.phi_slices, compiler::kSlowSliceFactor * s.n_max, s.max_trials,
               s.n_max, s.max_depth, loss);
}

}  // namespace

int run_bake(const BakeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const auto materials = compiler::load_material_library(args.library, args.overrides);
  spdlog::info("{}: {} materials", args.library, materials.size());
  Progress progress;
  compiler::BakeOptions options;
  options.threads = args.threads;
  options.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
  const auto summaries = compiler::bake_library(materials, args.output, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("%-24s %-14s %7s %8s %10s %7s %17s %9s\n", "material", "model", "slices", "leaves", "bytes", "trials",
              "albedo", "cpu s");
  std::string timings = "{\n  \"materials\": {";
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const auto& s = summaries[i];
    std::printf("%-24s %-14s %7d %8zu %10zu %7.3f %8.4f..%-7.4f %9.3f\n", s.name.c_str(), s.model.c_str(),
                s.theta_slices * s.phi_slices, s.leaves, s.stored_bytes, s.mean_trials, s.albedo_min, s.albedo_max, s.cpu_seconds);
    timings += (i ? ",\n    " : "\n    ") + json_string(s.name) + ": " + std::to_string(s.cpu_seconds);
    if (s.slices_stored_black > 0)
      spdlog::warn("{}: {} of {} slices have f·cos below 1e-30 everywhere (beyond what float bounds keep): stored black, "
                   "sample() reports a zero albedo there",
                   s.name, s.slices_stored_black, s.theta_slices * s.phi_slices);
    if (s.slow_slices > 0) warn_of_slow_slices(s);
  }
  timings += "\n  },\n  \"wall_seconds\": " + std::to_string(wall) + "\n}\n";
  std::printf("wrote %s in %.2f s\n", args.output.c_str(), wall);
  std::ofstream(timings_path(args.output)) << timings;
  return 0;
}

}  // namespace brdfbake::cli
