// The directional albedo quadrature: a slice of a mirror-symmetric model whose wo lies in the
// plane y = 0 is integrated from one half of every ring. Rotating wo about the normal leaves
// the albedo of an isotropic model unchanged, so the half-ring result must agree with the
// full-ring one at a rotated wo to the quadrature's tolerance, at a little over half the cost.
#include <gtest/gtest.h>

#include <cmath>

#include "albedo_quadrature.h"
#include "brdfbake/compiler/material_library.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

TEST(AlbedoQuadrature, HalfRingsForASymmetricSliceMatchFullRingsAtARotatedIncidence) {
  TempDir dir;
  int compared = 0;
  for (const CatalogueEntry& c : analytic_catalogue()) {
    if (c.anisotropic || c.expensive) continue;
    write_text(dir.path("lib.json"), library_json({c.json}));
    const auto specs = compiler::load_material_library(dir.path("lib.json"), {});
    const BrdfModel brdf = compiler::make_brdf(specs[0]);
    ASSERT_TRUE(brdf.mirror_symmetric()) << c.name;
    for (double theta : {0.3, 1.0, 1.45}) {
      const double s = std::sin(theta), z = std::cos(theta);
      std::uint64_t half_cost = 0, full_cost = 0;
      const double half = compiler::directional_albedo(brdf, Dir{s, 0, z}, false, &half_cost);
      const double full = compiler::directional_albedo(brdf, Dir{s * std::cos(0.7), s * std::sin(0.7), z}, false, &full_cost);
      EXPECT_NEAR(half, full, 3e-5 * full) << c.name << " θ=" << theta;
      EXPECT_LT(double(half_cost), 0.6 * double(full_cost)) << c.name << " θ=" << theta;
      ++compared;
    }
  }
  EXPECT_GE(compared, 30);
}

}  // namespace
}  // namespace brdfbake::test
