// The probes every leaf gets after the image has bounded it: where the bound is below what g
// reaches in the leaf (what an image that missed a peak would leave), they must find that and
// raise the bound above g's max there.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/random.h"
#include "evaluation_image.h"
#include "quadtree_builder.h"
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
    fb::encode_span(x0, x0 + size, x0, x0 + size, &qx, &qw);
    fb::encode_span(y0, y0 + size, y0, y0 + size, &qy, &qh);
    const fb::Leaf leaf(qx, qy, qw, qh, 0.0f);
    std::uint64_t evaluations = 0;
    const double low = 0.97 * peak;
    EXPECT_GE(compiler::probed_bound(brdf, incident, map, leaf, low, 1000 + k, "m", &evaluations), peak) << "leaf " << k;
    EXPECT_EQ(compiler::probed_bound(brdf, incident, map, leaf, 1.01 * peak, 1000 + k, "m", &evaluations), 1.01 * peak);
  }
}

}  // namespace
}  // namespace brdfbake::test
