// The subcommands of the `brdfbake` command line. Each returns the process exit code and
// throws (InputError, std::runtime_error) on failure; main() turns that into one line.
#pragma once

#include <cstdint>
#include <string>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::cli {

struct BakeArgs {
  std::string library, output;
  int threads = 0;
  compiler::SettingOverrides overrides;
};
int run_bake(const BakeArgs& args);

struct InspectArgs {
  std::string file;
  bool json = false;
};
int run_inspect(const InspectArgs& args);

struct SampleArgs {
  std::string file, material;
  double theta_deg = 0, phi_deg = 0;
  std::uint64_t count = 0, seed = 1;
  bool blend = false;  // SliceChoice::blend instead of the nearest slice
};
int run_sample(const SampleArgs& args);

// Lists the models, their parameters, defaults and valid ranges; or, as Markdown, the table
// README.md holds (a test compares the two).
int run_models();
int run_models_markdown();

// Where bake records the time it took per material (kept out of the baked file, which must be
// byte-identical across runs): "<file>.timings.json".
std::string timings_path(const std::string& baked_file);

}  // namespace brdfbake::cli
