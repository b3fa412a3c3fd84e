// Peak memory of `brdfbake bake` against the size of the library: each library (five isotropic
// models, parameters varying per entry, 90 slices; or measured materials, each naming one
// synthetic MERL-layout file) is baked by the brdfbake command next to this program, in a child
// process whose peak resident set (getrusage's ru_maxrss) and wall time are printed. A bake
// that holds only the materials in flight stays nearly flat.
// Usage: brdfbake_bake_memory_benchmark [--materials N...] [--measured N...] [--threads T]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "synthetic_library.h"

namespace {

struct Run {
  double seconds = 0, peak_mb = 0;
  bool ok = false;
};

// `brdfbake bake LIB -o OUT --no-reuse [--threads T]` in a child; its peak RSS and wall time.
Run bake(const std::string& tool, const std::string& library, const std::string& out, int threads) {
  std::vector<std::string> args = {tool, "bake", library, "-o", out, "--no-reuse"};
  if (threads > 0) args.insert(args.end(), {"--threads", std::to_string(threads)});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);  // or the child, reopening stdout, writes this process's buffer again
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    ::execv(tool.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  Run r;
  if (pid > 0 && ::wait4(pid, &status, 0, &usage) == pid) {
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    r.peak_mb = double(usage.ru_maxrss) / 1024;  // kilobytes on Linux
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> counts = {1000, 5000}, measured;
  int threads = 0;
  CLI::App app{"Peak memory of a bake against the library's size"};
  CLI::Option* analytic = app.add_option("--materials", counts, "Analytic library sizes to bake (default 1000 5000 unless --measured)");
  analytic->check(CLI::Range(1, 100000));
  app.add_option("--measured", measured, "Sizes of measured libraries to bake too")->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, "Bake threads (default: all cores)");
  CLI11_PARSE(app, argc, argv);
  if (!measured.empty() && analytic->count() == 0) counts.clear();
  const std::string tool = (std::filesystem::canonical("/proc/self/exe").parent_path() / "brdfbake").string();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("brdfbake-memory-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf("%10s %10s %10s %14s %12s\n", "library", "materials", "wall s", "peak RSS MB", "file MB");
  const std::string library = (dir / "lib.json").string(), out = (dir / "lib.brdfbake").string();
  auto run = [&](const char* kind, int n) {
    const Run r = bake(tool, library, out, threads);
    if (!r.ok) {
      std::fprintf(stderr, "the bake of %d %s materials failed\n", n, kind);
      return false;
    }
    std::printf("%10s %10d %10.1f %14.1f %12.1f\n", kind, n, r.seconds, r.peak_mb, double(std::filesystem::file_size(out)) / (1 << 20));
    std::fflush(stdout);
    return true;
  };
  for (int n : counts) {
    brdfbake::tools::write_synthetic_library(library, n);
    if (!run("analytic", n)) return 1;
  }
  if (!measured.empty()) brdfbake::tools::write_synthetic_merl_file((dir / "m.binary").string());
  for (int n : measured) {
    brdfbake::tools::write_measured_library(library, "m.binary", n);
    if (!run("measured", n)) return 1;
  }
  std::filesystem::remove_all(dir);
  return 0;
}
