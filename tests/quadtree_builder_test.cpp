// The probes every leaf gets after the image has bounded it: where the bound is below what g
// reaches in the leaf (what an image that missed a peak would leave), they must find that and
// raise the bound above g's max there.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/random.h"
#include "brdfbake/slice_incident.h"
#include "albedo/albedo_quadrature.h"
#include "image/evaluation_image.h"
#include "model/bake_model.h"
#include "tree/quadtree_builder.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// A narrow Ward lobe (α 0.02, ~0.01 wide on the disk) inside a finest leaf (1/16 of the disk
// wide) placed at random around the mirror direction, its bound given 3 % under g's peak there:
// 8 random probes rarely land on the lobe's top (they alone miss it in most of these leaves),
// and the local search from the best of them has to climb to it. Raised above the peak in
// every one of 40 leaves, and left as it was when the given bound is already above it.
TEST(QuadtreeBuilder, ProbesRaiseABoundThatMissedANarrowPeak) {
  const auto material = parse_material(R"({"name": "m", "model": "ward", "params": {"rho_d": 0.0, "rho_s": 0.5, "alpha_x": 0.02}})");
  const BrdfModel& brdf = material->brdf;
  const DiskMap map = material->spec.disk_map;
  const Dir wo = incident_dir(35, 0);
  const BrdfModel::Incident incident = brdf.incident(wo);
  double mx, my;
  direction_to_disk(map, reflect_about_normal(wo), &mx, &my);
  const double peak = compiler::disk_function(brdf, incident, map, mx, my, "m");
  const double size = 2.0 / 32;
  detail::Pcg32 rng(7);
  for (int k = 0; k < 40; ++k) {
    const double x0 = mx - size * (0.1 + 0.8 * rng.next_double()), y0 = my - size * (0.1 + 0.8 * rng.next_double());
    std::uint16_t qx, qy, qw, qh;
    encode_span(x0, x0 + size, x0, x0 + size, &qx, &qw);
    encode_span(y0, y0 + size, y0, y0 + size, &qy, &qh);
    const fb::Leaf leaf(qx, qy, qw, qh, 0.0f);
    std::uint64_t evaluations = 0;
    const double low = 0.97 * peak;
    EXPECT_GE(compiler::probed_bound(brdf, incident, map, leaf, low, 1000 + k, "m", &evaluations), peak) << "leaf " << k;
    EXPECT_EQ(compiler::probed_bound(brdf, incident, map, leaf, 1.01 * peak, 1000 + k, "m", &evaluations), 1.01 * peak);
  }
}

// Two slices whose image integral is over 1 % off while the adaptive albedo is right: a
// Cook–Torrance lobe (m 0.05) a few coarse cells wide, whose image interpolates vertices over
// its convex tails (~2 % high), and a Ward lobe (α 0.01) squeezed against the rim at 79°,
// narrower than a cell (~28 % high). The checked integral agrees with the albedo, so each slice
// keeps its adaptive albedo (bit for bit the first pass with the same image, and within 1e-6
// of the thorough one) instead of also paying for the thorough rule.
TEST(QuadtreeBuilder, TheImagesOwnErrorSendsNoSliceToTheThoroughAlbedo) {
  struct Case {
    const char* entry;
    double theta_deg;
  };
  const Case cases[] = {{R"({"name": "m", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.05}})", 30},
                        {R"({"name": "m", "model": "ward", "params": {"rho_d": 0, "rho_s": 1, "alpha_x": 0.01}})", 79}};
  for (const Case& c : cases) {
    const auto material = parse_material(c.entry);
    const BrdfModel& brdf = material->brdf;
    const DiskMap map = material->spec.disk_map;
    const compiler::BakeSettings settings;  // depth 5: a 256 grid, 128 where that resolves g
    const float theta = compiler::slice_theta(int(c.theta_deg), 90);
    const Dir wo = fb::slice_incident(theta, 0.0f).wo;
    std::uint64_t evaluations = 0;
    const double thorough = compiler::directional_albedo(brdf, wo, true, &evaluations);
    double first_pass = 0;
    {
      const compiler::EvaluationImage image(brdf, wo, map, compiler::EvaluationImage::resolution_for(settings.max_depth), "m",
                                            compiler::EvaluationImage::coarsest_resolution_for(settings.max_depth));
      EXPECT_GT(image.integral(), 1.01 * thorough) << c.entry;
      EXPECT_NEAR(image.checked_integral(brdf, wo, "m", &evaluations), thorough, 2e-3 * thorough) << c.entry;
      first_pass = compiler::directional_albedo(brdf, wo, false, &evaluations, &image);
    }
    const compiler::BuiltSlice slice = compiler::build_slice(brdf, theta, 0.0f, map, settings, 1, "m");
    EXPECT_EQ(slice.integral, first_pass) << c.entry << ": the slice took the thorough rule";
    EXPECT_NEAR(slice.integral, thorough, 1e-6 * thorough) << c.entry;
  }
}

// A shallow tree's leaves are bounded from the default depth's image. At depth 3 the leaves
// are an eighth of the disk wide, and an image of 8 cells a finest leaf (64 across) left this
// slice of the 45-slice test catalogue with a leaf 31 % under g, which the leaves' 8 probes and
// 32-step search did not find; 4096 random points a leaf find it (85 of them over).
TEST(QuadtreeBuilder, AShallowTreesBoundsComeFromTheDefaultImage) {
  struct Case {
    const char* entry;
    int theta_index;  // of 45 slices
    double phi;
  };
  const Case cases[] = {
      {R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})", 31, kPi / 4}};
  for (const Case& c : cases) {
    const auto material = parse_material(c.entry);
    compiler::BakeSettings settings;
    settings.max_depth = 3;
    const float theta = compiler::slice_theta(c.theta_index, 45), phi = float(c.phi);
    const compiler::BuiltSlice slice = compiler::build_slice(material->brdf, theta, phi, material->spec.disk_map, settings, 5, "m");
    const BrdfModel::Incident incident = material->brdf.incident(fb::slice_incident(theta, phi).wo);
    detail::Pcg32 rng(31);
    for (const fb::Leaf& leaf : slice.leaves) {
      if (!(leaf.bound() > 0)) continue;
      for (int k = 0; k < 4096; ++k) {
        double px, py;
        fb::leaf_point(leaf, rng.next_double(), rng.next_double(), &px, &py);
        if (px * px + py * py >= 1) continue;
        ASSERT_LE(compiler::disk_function(material->brdf, incident, material->spec.disk_map, px, py, "m"), double(leaf.bound()))
            << c.entry << " at (" << px << ", " << py << ")";
      }
    }
  }
}

// A crest thinner than the image's cells (Ward αx 0.001, αy 0.5) leaves the image's integral no
// check on the half-vector rule: the slice keeps that rule's first pass, within 2e-5 of the
// thorough one, and never pays for the thorough pass (which the image's disagreement had
// triggered on 21 of 54 slices of an 18 × 5 bake).
TEST(QuadtreeBuilder, ACrestSliceKeepsTheHalfVectorFirstPass) {
  const auto material = parse_material(R"({"name": "m", "model": "ward", "params": {"rho_d": 0.2, "rho_s": 0.7, "alpha_x": 0.001, "alpha_y": 0.5}})");
  ASSERT_TRUE(compiler::has_crest(material->brdf));
  compiler::BakeSettings settings;
  for (const int t : {4, 8, 12}) {
    const float theta = compiler::slice_theta(t, 18), phi = float(kPi / 2);
    const compiler::BuiltSlice slice = compiler::build_slice(material->brdf, theta, phi, material->spec.disk_map, settings, 9, "m");
    std::uint64_t thorough_cost = 0;
    const double thorough = compiler::directional_albedo(material->brdf, fb::slice_incident(theta, phi).wo, true, &thorough_cost);
    EXPECT_NEAR(slice.integral, thorough, 2e-5 * thorough) << "θ " << theta;
    EXPECT_LT(slice.evaluations, thorough_cost) << "θ " << theta;
  }
}

// A lobe whose g stays below 1e-30 (Lafortune |c·wo| ≤ 0.5 to the power 50: albedo 5e-57 at
// 11.25°) is stored black, no leaf picked and albedo 0, and flagged so the bake says so; with
// bounds kept it had 1e26 mean trials (floats near their smallest normal keep no 8 significant
// bits). At 78.75° the same lobe (albedo 2.5e-19) is baked as any other.
TEST(QuadtreeBuilder, ASliceWhoseGStaysBelowFloatRangeIsStoredBlack) {
  const auto material = parse_material(
      R"({"name": "m", "model": "lafortune", "params": {"rho_d": 0, "lobes": [{"cx": -0.5, "cy": 0.3, "cz": -0.9, "n": 50, "rho_s": 1}]}})");
  compiler::BakeSettings settings;
  const compiler::BuiltSlice faint = compiler::build_slice(material->brdf, compiler::slice_theta(1, 8), 0.0f, material->spec.disk_map, settings, 3, "m");
  EXPECT_TRUE(faint.below_least_peak);
  EXPECT_EQ(faint.envelope, 0.0);
  EXPECT_EQ(faint.integral, 0.0);
  for (const fb::Leaf& leaf : faint.leaves) EXPECT_EQ(leaf.bound(), 0.0f);
  const compiler::BuiltSlice dim = compiler::build_slice(material->brdf, compiler::slice_theta(7, 8), 0.0f, material->spec.disk_map, settings, 3, "m");
  EXPECT_FALSE(dim.below_least_peak);
  EXPECT_NEAR(dim.integral, 2.503e-19, 1e-3 * 2.503e-19);
  EXPECT_LT(dim.envelope / dim.integral, 10.0);
}

}  // namespace
}  // namespace brdfbake::test
