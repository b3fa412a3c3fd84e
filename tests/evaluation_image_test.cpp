// The evaluation image: a slice whose g the coarse grid resolves keeps it, and is then exactly
// the image built at that resolution; one with a lobe about as narrow as the coarse spacing is
// refined to exactly the fine image. Either way a node's bound covers g over its square, also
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

TEST(EvaluationImage, StaysOnTheCoarseGridWhereItResolvesTheSlice) {
  const int fine = compiler::EvaluationImage::resolution_for(kDepth), coarse = compiler::EvaluationImage::coarsest_resolution_for(kDepth);
  ASSERT_EQ(2 * coarse, fine);
  for (const char* material : {R"({"name": "m", "model": "lambert", "params": {"albedo": 0.5}})",
                               R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.8, "n": 20}})",
                               R"({"name": "m", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.2}})"}) {
    for (double theta : {0.0, 40.0, 60.0}) {
      const Slice s = make_slice(material, theta, 30);
      const compiler::EvaluationImage image = adaptive_image(s);
      const compiler::EvaluationImage direct(s.brdf(), s.wo, s.map(), coarse, "m");
      EXPECT_EQ(image.resolution(), coarse) << material << " θ " << theta;
      EXPECT_EQ(image.evaluations(), direct.evaluations()) << material << " θ " << theta;
      expect_same_nodes(image, direct, std::string(material) + " θ " + std::to_string(theta));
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
