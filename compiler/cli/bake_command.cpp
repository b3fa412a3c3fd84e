#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>

#include "brdfbake/compiler/bake.h"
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
  }
  timings += "\n  },\n  \"wall_seconds\": " + std::to_string(wall) + "\n}\n";
  std::printf("wrote %s in %.2f s\n", args.output.c_str(), wall);
  std::ofstream(timings_path(args.output)) << timings;
  return 0;
}

}  // namespace brdfbake::cli
