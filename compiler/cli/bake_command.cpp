#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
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

// The materials the arguments ask for: --only, --scene, then --shard, each narrowing the last.
std::vector<compiler::MaterialSpec> chosen_materials(const BakeArgs& args, std::vector<compiler::MaterialSpec> materials) {
  if (!args.only.empty()) materials = compiler::select_materials(materials, args.only, args.library + ": --only");
  if (!args.scene.empty())
    materials = compiler::select_materials(materials, compiler::read_scene_file(args.scene), args.library + ": --scene " + args.scene);
  if (!args.shard.empty()) {
    int index = -1, count = 0;
    char rest = 0;
    if (std::sscanf(args.shard.c_str(), "%d/%d%c", &index, &count, &rest) != 2)
      throw compiler::InputError("--shard " + args.shard + ": expected I/N, e.g. 0/4");
    materials = compiler::shard_of(materials, index, count);
  }
  return materials;
}

// A path as a Make rule writes it: spaces, '#' and '\' escaped by a backslash, '$' doubled.
std::string make_escaped(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == ' ' || c == '#' || c == '\\') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

// "OUT: LIBRARY [SCENE] MEASURED...", absolute paths, written under a temporary name and renamed.
void write_depfile(const BakeArgs& args, const std::vector<compiler::MaterialSpec>& materials) {
  namespace fs = std::filesystem;
  auto absolute = [](const std::string& p) { return make_escaped(fs::absolute(p).lexically_normal().string()); };
  std::string rule = absolute(args.output) + ":";
  std::vector<std::string> inputs = {args.library};
  if (!args.scene.empty()) inputs.push_back(args.scene);
  for (const auto& m : materials)
    if (!m.measured_path.empty()) inputs.push_back(m.measured_path);
  for (const std::string& in : inputs) rule += " \\\n  " + absolute(in);
  const std::string tmp = args.depfile + ".tmp-" + std::to_string(::getpid());
  std::ofstream(tmp) << rule << "\n";
  std::error_code ec;
  fs::rename(tmp, args.depfile, ec);
  if (ec) throw std::runtime_error(args.depfile + ": cannot write depfile: " + ec.message());
}

}  // namespace

int run_bake(const BakeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  auto library = compiler::load_material_library(args.library, args.overrides, compiler::MeasuredTables::checked);
  std::vector<std::string> library_names;
  for (const auto& m : library) library_names.push_back(m.name);
  const auto materials = chosen_materials(args, std::move(library));  // the library held once
  spdlog::info("{}: {} materials, {} to bake", args.library, library_names.size(), materials.size());
  Progress progress;
  compiler::BakeOptions options;
  options.threads = args.threads;
  options.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
  options.warn = [](const std::string& w) { spdlog::warn("{}", w); };
  if (!args.no_reuse) options.reuse_from = {args.reuse.empty() ? args.output : args.reuse};
  options.library_names = std::move(library_names);
  const compiler::BakeReport report = compiler::bake(materials, args.output, options);
  const auto& summaries = report.materials;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("%-24s %-14s %7s %8s %10s %7s %17s %9s\n", "material", "model", "slices", "leaves", "bytes", "trials",
              "albedo", "cpu s");
  std::string timings = "{\n  \"materials\": {";  // the materials baked this time
  std::size_t timed = 0;
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const auto& s = summaries[i];
    if (s.reused) {
      std::printf("%-24s %-14s %7d %8s %10zu %7s %17s %9s\n", s.name.c_str(), s.model.c_str(), s.theta_slices * s.phi_slices,
                  "-", s.stored_bytes, "-", "reused", "-");
      continue;
    }
    std::printf("%-24s %-14s %7d %8zu %10zu %7.3f %8.4f..%-7.4f %9.3f\n", s.name.c_str(), s.model.c_str(),
                s.theta_slices * s.phi_slices, s.leaves, s.stored_bytes, s.mean_trials, s.albedo_min, s.albedo_max, s.cpu_seconds);
    timings += (timed++ ? ",\n    " : "\n    ") + json_string(s.name) + ": " + std::to_string(s.cpu_seconds);
    if (s.slices_stored_black > 0)
      spdlog::warn("{}: {} of {} slices have f·cos below 1e-30 everywhere (beyond what float bounds keep): stored black, "
                   "sample() reports a zero albedo there",
                   s.name, s.slices_stored_black, s.theta_slices * s.phi_slices);
    if (s.slow_slices > 0) warn_of_slow_slices(s);
  }
  timings += "\n  },\n  \"wall_seconds\": " + std::to_string(wall) + "\n}\n";
  std::ofstream(timings_path(args.output)) << timings;
  if (!args.depfile.empty()) write_depfile(args, materials);
  spdlog::info("wrote {} in {:.2f} s", args.output, wall);
  std::printf("rebuilt %zu, reused %zu, removed %zu\n", report.rebuilt, report.reused, report.removed);
  return 0;
}

int run_merge(const MergeArgs& args) {
  compiler::merge_baked_files(args.inputs, args.output);
  spdlog::info("merged {} files into {}", args.inputs.size(), args.output);
  return 0;
}

}  // namespace brdfbake::cli
