#include <gtest/gtest.h>

#include "brdfbake/compiler/material_library.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(MaterialLibrary, DefaultsOverridesAndAnisotropyAreApplied) {
  TempDir dir;
  write_text(dir.path("library.json"), R"({"defaults": {"slices": 60, "n_max": 3},
    "materials": [{"name": "w", "model": "ward", "params": {"alpha_x": 0.1, "alpha_y": 0.3}},
                  {"name": "l", "model": "lambert", "slices": 12}]})");
  auto specs = compiler::load_material_library(dir.path("library.json"), {});
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].settings.theta_slices, 60);
  EXPECT_EQ(specs[0].settings.phi_slices, 16);  // anisotropic: 22.5° azimuth steps by default
  EXPECT_EQ(specs[0].azimuths.count, 5);        // stored over [0, π/2]: Ward is mirror-symmetric
  EXPECT_DOUBLE_EQ(specs[0].azimuths.symmetry.period, kPi);  // and symmetric under a half turn
  EXPECT_DOUBLE_EQ(specs[0].settings.n_max, 3);
  EXPECT_EQ(specs[1].settings.theta_slices, 12);
  EXPECT_EQ(specs[1].settings.phi_slices, 1);
  EXPECT_EQ(specs[1].coefficients, std::vector<double>({0.8}));  // default albedo
  compiler::SettingOverrides o;
  o.theta_slices = 90;
  o.max_depth = 4;
  specs = compiler::load_material_library(dir.path("library.json"), o);
  EXPECT_EQ(specs[1].settings.theta_slices, 90);
  EXPECT_EQ(specs[1].settings.max_depth, 4);
}

}  // namespace
}  // namespace brdfbake::test
