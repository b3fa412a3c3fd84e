// RGB materials: the luminance the sampler follows is the luminance of the three channels,
// whether it is evaluated channel by channel or (when the channels differ only in
// coefficients a model declares affine, models.h) by one evaluation at mixed coefficients.
// A coefficient wrongly declared affine makes the two differ far beyond float rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/random.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(RgbLuminance, IsTheLuminanceOfTheChannelsForEveryColourParameter) {
  const std::vector<std::string> entries = {
      R"({"name": "lambert", "model": "lambert", "params": {"albedo": [0.9, 0.4, 0.1]}})",
      R"({"name": "lewis", "model": "lewis", "params": {"kd": [0.5, 0.2, 0.1], "ks": [0.1, 0.3, 0.6], "n": 40}})",
      R"({"name": "lewis_n", "model": "lewis", "params": {"kd": 0.2, "ks": 0.5, "n": [10, 40, 200]}})",
      R"({"name": "blinn", "model": "blinn", "params": {"kd": [0.5, 0.2, 0.1], "ks": [0.1, 0.3, 0.6], "n": 80}})",
      R"({"name": "phong", "model": "phong", "params": {"kd": [0.5, 0.2, 0.1], "ks": [0.4, 0.3, 0.2], "n": 30}})",
      R"({"name": "ward", "model": "ward", "params": {"rho_d": [0.3, 0.1, 0.05], "rho_s": [0.1, 0.2, 0.4], "alpha_x": 0.15}})",
      R"({"name": "ward_alpha", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": [0.05, 0.1, 0.3]}})",
      R"({"name": "cook", "model": "cook_torrance", "params": {"kd": [0.3, 0.2, 0.1], "ks": [0.2, 0.5, 0.7], "m": 0.2, "f0": 0.5}})",
      R"({"name": "cook_f0", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.2, "f0": [0.9, 0.6, 0.3]}})",
      R"({"name": "minnaert", "model": "minnaert", "params": {"rho": [0.8, 0.5, 0.2], "k": 0.6}})",
      R"({"name": "coupled", "model": "coupled", "params": {"rd": [0.7, 0.4, 0.1], "f0": 0.04, "roughness": 0.3}})",
      R"({"name": "ashikhmin", "model": "ashikhmin_shirley", "params": {"rd": [0.6, 0.3, 0.1], "rs": 0.2, "nu": 50, "nv": 50}})",
      R"({"name": "ashikhmin_rs", "model": "ashikhmin_shirley", "params": {"rd": [0.6, 0.3, 0.1], "rs": [0.1, 0.2, 0.4], "nu": 50, "nv": 50}})",
      R"({"name": "poulin", "model": "poulin_fournier", "params": {"kd": [0.5, 0.3, 0.1], "ks": [0.1, 0.2, 0.5], "n": 30, "spacing": 0.5, "height": 0}})",
  };
  TempDir dir;
  write_text(dir.path("lib.json"), library_json(entries));
  const auto specs = compiler::load_material_library(dir.path("lib.json"), {});
  ASSERT_EQ(specs.size(), entries.size());
  detail::Pcg32 rng(5);
  for (const auto& spec : specs) {
    const BrdfModel brdf = compiler::make_brdf(spec);
    for (int k = 0; k < 2000; ++k) {
      auto direction = [&]() {
        const double z = 0.02 + 0.98 * rng.next_double(), p = 2 * kPi * rng.next_double(), r = std::sqrt(1 - z * z);
        return Dir{r * std::cos(p), r * std::sin(p), z};
      };
      const Dir wi = direction(), wo = direction();
      const double expected = luminance(brdf.eval_rgb(wi, wo));  // the channels, each rounded to float
      EXPECT_NEAR(brdf.eval_luminance(wi, wo), expected, 1e-6 * expected + 1e-30) << spec.name;
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
