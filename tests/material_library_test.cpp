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
  EXPECT_EQ(specs[0].settings.phi_slices, 8);   // anisotropic: azimuth slices
  EXPECT_DOUBLE_EQ(specs[0].phi_period, kPi);   // Ward is symmetric under a half turn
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
