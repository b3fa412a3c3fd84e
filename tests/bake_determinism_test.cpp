// The same library gives byte-identical files for one and two threads.
#include <gtest/gtest.h>

#include "brdfbake/compiler/bake.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(BakeDeterminism, OneAndTwoThreadsWriteTheSameBytes) {
  TempDir dir;
  const std::string lib = dir.path("library.json");
  write_text(lib, library_json(catalogue_entries(), R"({"slices": 20})"));
  const auto specs = compiler::load_material_library(lib, {});
  compiler::BakeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  compiler::bake_library(specs, dir.path("a.brdfbake"), one);
  compiler::bake_library(specs, dir.path("b.brdfbake"), two);
  const std::string a = read_bytes(dir.path("a.brdfbake")), b = read_bytes(dir.path("b.brdfbake"));
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "files differ";
}

}  // namespace
}  // namespace brdfbake::test
