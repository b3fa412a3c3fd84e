// brdfbake_synthetic_merl: writes one of the synthetic tables in the MERL layout that the tests
// and benchmarks share (tools/synthetic_library.h: smooth, glossy, sheen, retro, holes), for
// scripts such as tools/figures.sh that need a measured material without a MERL download.
// Usage: brdfbake_synthetic_merl KIND FILE
#include <cstdio>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "synthetic_library.h"

int main(int argc, char** argv) {
  std::string kind, file;
  CLI::App app{"Write a synthetic table in the MERL binary layout"};
  app.add_option("kind", kind, "smooth, glossy, sheen, retro or holes")->required()->check(CLI::IsMember({"smooth", "glossy", "sheen", "retro", "holes"}));
  app.add_option("file", file, "Output .binary file")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    brdfbake::tools::write_synthetic_merl_file(file, kind);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_synthetic_merl: %s\n", e.what());
    return 1;
  }
  return 0;
}
