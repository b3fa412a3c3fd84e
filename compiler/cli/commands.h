// The subcommands of the `brdfbake` command line. Each returns the process exit code and
// throws (InputError, std::runtime_error) on failure; main() turns that into one line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::cli {

struct BakeArgs {
  std::string library, output;
  int threads = 0;
  compiler::SettingOverrides overrides;
  std::string reuse;                  // --reuse OLD: take materials from OLD instead of OUT
  bool no_reuse = false;              // --no-reuse: rebuild every material
  std::vector<std::string> only;      // --only NAME,...: bake just these
  std::string scene;                  // --scene FILE: bake just the names it lists
  std::string shard;                  // --shard I/N: bake the I-th of N shares
  std::string depfile;                // --depfile FILE: Make-style dependencies of OUT
};
// Ends its stdout with the line "rebuilt R, reused U, removed D".
int run_bake(const BakeArgs& args);

struct DiffArgs {
  std::string a, b;
  bool json = false;
};
// 0 when A and B hold the same materials with the same content, 1 when they differ (printed
// as a table, or one JSON object); throws on an unreadable or damaged file (exit status 2).
int run_diff(const DiffArgs& args);

struct VerifyArgs {
  std::string file;
};
// Exit 0 when every part of the file passes the runtime's checks; throws the error otherwise.
int run_verify(const VerifyArgs& args);

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output;
};
int run_merge(const MergeArgs& args);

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
