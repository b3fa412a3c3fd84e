// Energy: for the energy-conserving models at their most reflective parameters, the baked
// albedo of every slice is at most 1 + 1 %. (Not claimed for phong, minnaert, beard_maxwell,
// schlick_* and blinn, whose definitions exceed 1: see README.md.)
#include <gtest/gtest.h>

#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(Energy, ConservingModelsNeverReflectMoreThanTheyReceive) {
  const std::vector<std::string> entries = {
      R"({"name": "lambert", "model": "lambert", "params": {"albedo": 1}})",
      R"({"name": "lewis_sharp", "model": "lewis", "params": {"kd": 0, "ks": 1, "n": 500}})",
      R"({"name": "lewis_mixed", "model": "lewis", "params": {"kd": 0.5, "ks": 0.5, "n": 5}})",
      R"({"name": "ward_balanced_sharp", "model": "ward", "params": {"rho_d": 0, "rho_s": 1, "alpha_x": 0.05, "variant": "balanced"}})",
      R"({"name": "ward_balanced_rough", "model": "ward", "params": {"rho_d": 0, "rho_s": 1, "alpha_x": 0.8, "variant": "balanced"}})",
      R"({"name": "cook_torrance_conductor", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.3, "f0": 1}})",
      R"({"name": "cook_torrance_rough", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 1, "f0": 1}})",
      R"({"name": "ashikhmin_shirley_diffuse", "model": "ashikhmin_shirley", "params": {"rd": 1, "rs": 0, "nu": 10}})",
      R"({"name": "ashikhmin_shirley_specular", "model": "ashikhmin_shirley", "params": {"rd": 0, "rs": 1, "nu": 100}})",
      R"({"name": "coupled_smooth", "model": "coupled", "params": {"rd": 1, "f0": 0.04, "roughness": 0.1}})",
      R"({"name": "coupled_rough", "model": "coupled", "params": {"rd": 1, "f0": 0.5, "roughness": 0.8}})",
      R"({"name": "oren_nayar", "model": "oren_nayar", "params": {"rho": 1, "sigma_deg": 60}})",
      R"({"name": "htsg_gold", "model": "htsg", "slices": 10, "params": {"sigma_um": 0.5, "tau_um": 3, "lambda_nm": 800, "n": 0.47, "k": 2.83}})",
      R"({"name": "poulin_fournier_white", "model": "poulin_fournier", "slices": 10, "params": {"kd": 1, "ks": 0, "spacing": 0.5}})",
      R"({"name": "poulin_fournier_glossy", "model": "poulin_fournier", "slices": 10, "params": {"kd": 0, "ks": 1, "n": 100, "height": -0.3}})",
  };
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json(entries, R"({"slices": 30})")));
  ASSERT_EQ(lib->size(), entries.size());
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    for (std::size_t s = 0; s < m.slice_count(); ++s) {
      const SliceInfo info = m.slice_info(s);
      EXPECT_LE(info.integral, 1.01) << m.name() << " θ=" << info.theta << " φ=" << info.phi;
      EXPECT_GT(info.integral, 0.0) << m.name();
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
