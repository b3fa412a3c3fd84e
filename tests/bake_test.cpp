// Bake orchestration (compiler/src/bake.cpp): which slices are built, and what is stored.
#include <gtest/gtest.h>

#include <algorithm>

#include "brdfbake/compiler/bake.h"
#include "brdfbake/runtime.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// At normal incidence wo is the normal for every azimuth: an anisotropic material's slices
// there are built once and stored for each azimuth, with the azimuth's own angle.
TEST(Bake, NormalIncidenceIsBuiltOnceForEveryAzimuth) {
  TempDir dir;
  const std::string lib = dir.path("library.json");
  write_text(lib, library_json({R"({"name": "brushed", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3}})"},
                               R"({"slices": 6, "phi_slices": 16})"));
  const auto specs = compiler::load_material_library(lib, {});
  compiler::BakeOptions options;
  options.threads = 2;
  std::size_t built = 0;
  options.progress = [&](std::size_t, std::size_t total) { built = total; };
  compiler::bake_library(specs, dir.path("out.brdfbake"), options);

  Library library;
  std::string error;
  ASSERT_TRUE(library.open(dir.path("out.brdfbake"), &error)) << error;
  const Material& m = library.material(0);
  const int azimuths = m.phi_slices();
  ASSERT_EQ(azimuths, 5);  // 16 over the full turn, a quarter of it stored
  EXPECT_EQ(built, m.slice_count() - (azimuths - 1));
  const SliceInfo first = m.slice_info(0);
  for (int p = 1; p < azimuths; ++p) {
    const SliceInfo s = m.slice_info(std::size_t(p));
    EXPECT_EQ(s.theta, 0.0f);
    EXPECT_GT(s.phi, m.slice_info(std::size_t(p - 1)).phi);
    EXPECT_EQ(s.integral, first.integral);
    EXPECT_EQ(s.envelope, first.envelope);
    EXPECT_EQ(s.node_count, first.node_count);
    EXPECT_EQ(s.leaf_count, first.leaf_count);
  }
  // The next elevation is built per azimuth: its slices differ.
  EXPECT_NE(m.slice_info(std::size_t(azimuths)).integral, m.slice_info(std::size_t(azimuths + 2)).integral);
}

}  // namespace
}  // namespace brdfbake::test
