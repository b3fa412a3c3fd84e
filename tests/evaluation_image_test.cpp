// The evaluation image: a slice whose g the coarse grid resolves keeps it (its vertices
// interpolated where a sparser grid resolves g); one with a lobe about as narrow as the coarse
// spacing is refined to exactly the fine image. Either way a node's bound covers g over its square, also
// across a ridge narrower than a cell of the fine grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "evaluation_image.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr int kDepth = 5;
constexpr const char* kThinRidge =
    R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})";

struct Slice {
  std::unique_ptr<const ParsedMaterial> material;
  Dir wo;
  const BrdfModel& brdf() const { return material->brdf; }
  DiskMap map() const { return material->spec.disk_map; }
};
Slice make_slice(const char* entry, double theta_deg, double phi_deg) { return {parse_material(entry), incident_dir(theta_deg, phi_deg)}; }

compiler::EvaluationImage adaptive_image(const Slice& s) {
  return compiler::EvaluationImage(s.brdf(), s.wo, s.map(), compiler::EvaluationImage::resolution_for(kDepth), "m",
                                   compiler::EvaluationImage::coarsest_resolution_for(kDepth));
}

void expect_same_nodes(const compiler::EvaluationImage& a, const compiler::EvaluationImage& b, const std::string& what) {
  for (int iy = 0; iy < (1 << kDepth); ++iy)
    for (int ix = 0; ix < (1 << kDepth); ++ix) {
      ASSERT_EQ(a.node_bound(kDepth, ix, iy), b.node_bound(kDepth, ix, iy)) << what << " node " << ix << ", " << iy;
      ASSERT_EQ(a.node_integral(kDepth, ix, iy), b.node_integral(kDepth, ix, iy)) << what << " node " << ix << ", " << iy;
    }
}

// Where the sparse grid (every fourth vertex) resolves g the coarse vertices are interpolated
// rather than evaluated: the image keeps the coarse resolution with fewer evaluations than the
// coarse image built directly, its node integrals stay within 0.2 % of that image's, its bounds
// are no looser than 5 % over all, and every node's bound covers g at 64 points of its square.
TEST(EvaluationImage, StaysOnTheCoarseGridWhereItResolvesTheSlice) {
  const int fine = compiler::EvaluationImage::resolution_for(kDepth), coarse = compiler::EvaluationImage::coarsest_resolution_for(kDepth);
  ASSERT_EQ(2 * coarse, fine);
  for (const char* material : {R"({"name": "m", "model": "lambert", "params": {"albedo": 0.5}})",
                               R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.8, "n": 20}})",
                               R"({"name": "m", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.2}})"}) {
    for (double theta : {0.0, 40.0, 60.0}) {
      const std::string what = std::string(material) + " θ " + std::to_string(theta);
      const Slice s = make_slice(material, theta, 30);
      const compiler::EvaluationImage image = adaptive_image(s);
      const compiler::EvaluationImage direct(s.brdf(), s.wo, s.map(), coarse, "m");
      EXPECT_EQ(image.resolution(), coarse) << what;
      EXPECT_LT(double(image.evaluations()), 0.8 * double(direct.evaluations())) << what;
      const BrdfModel::Incident incident = s.brdf().incident(s.wo);
      const int side = 1 << kDepth;
      const double size = 2.0 / side, total = direct.node_integral(0, 0, 0);
      double volume = 0, direct_volume = 0;
      for (int iy = 0; iy < side; ++iy)
        for (int ix = 0; ix < side; ++ix) {
          EXPECT_NEAR(image.node_integral(kDepth, ix, iy), direct.node_integral(kDepth, ix, iy), 2e-3 * total) << what;
          const double bound = image.node_bound(kDepth, ix, iy);
          volume += bound, direct_volume += direct.node_bound(kDepth, ix, iy);
          for (int b = 0; b < 8; ++b)
            for (int a = 0; a < 8; ++a) {
              const double px = -1 + (ix + (a + 0.5) / 8) * size, py = -1 + (iy + (b + 0.5) / 8) * size;
              if (px * px + py * py >= 1) continue;
              ASSERT_LE(compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m"), bound) << what << " node " << ix << ", " << iy;
            }
        }
      EXPECT_LT(volume, 1.05 * direct_volume) << what;
    }
  }
}

TEST(EvaluationImage, RefinesTheGridWhereALobeIsAsNarrowAsItsSpacing) {
  const int fine = compiler::EvaluationImage::resolution_for(kDepth);
  for (const char* material : {R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.8, "n": 10000}})", kThinRidge}) {
    const Slice s = make_slice(material, 40, 30);
    const compiler::EvaluationImage image = adaptive_image(s);
    const compiler::EvaluationImage direct(s.brdf(), s.wo, s.map(), fine, "m");
    EXPECT_EQ(image.resolution(), fine) << material;
    // The coarse pass reaches a little further out beyond the rim: a few vertices never read.
    EXPECT_GE(image.evaluations(), direct.evaluations()) << material;
    EXPECT_LT(double(image.evaluations()), 1.02 * double(direct.evaluations())) << material;
    expect_same_nodes(image, direct, material);
  }
}

TEST(EvaluationImage, BoundsTheCrestOfARidgeNarrowerThanACell) {
  // Ward–Dür αx 0.01, αy 0.3 at 84°, φ 67.5° (a slice of a 90 × 5 bake): near (−0.285, −0.375)
  // the ridge is 1.5 cells of the 256 grid wide and its crest 35 % above the vertices beside
  // it. Corner max plus curvature margin bounded node (11, 10) by 19.59; g reaches 20.80.
  const Slice s = make_slice(kThinRidge, 84, 67.5);
  const compiler::EvaluationImage image = adaptive_image(s);
  const BrdfModel::Incident incident = s.brdf().incident(s.wo);
  const double size = 2.0 / (1 << kDepth);
  constexpr int kScan = 400;
  for (int iy = 9; iy <= 11; ++iy)
    for (int ix = 10; ix <= 12; ++ix) {
      double peak = 0;
      for (int j = 0; j <= kScan; ++j)
        for (int i = 0; i <= kScan; ++i) {
          const double px = -1 + (ix + double(i) / kScan) * size, py = -1 + (iy + double(j) / kScan) * size;
          if (px * px + py * py < 1) peak = std::max(peak, compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m"));
        }
      EXPECT_GE(image.node_bound(kDepth, ix, iy), peak) << "node " << ix << ", " << iy;
      if (ix == 11 && iy == 10) {
        EXPECT_GT(peak, 20.5) << "the scan no longer crosses the crest";
      }
    }
}

}  // namespace
}  // namespace brdfbake::test
