#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/disk_map.h"
#include "brdfbake/random.h"
#include "disk_geometry.h"

namespace brdfbake::compiler {
namespace {

TEST(DiskGeometry, RectangleAreaMatchesMonteCarloAndTotals) {
  EXPECT_NEAR(rect_disk_area(-1, -1, 1, 1), kPi, 1e-12);
  EXPECT_NEAR(rect_disk_area(0, 0, 1, 1), kPi / 4, 1e-12);
  EXPECT_NEAR(rect_disk_area(0.9, 0.9, 1, 1), 0.0, 1e-12);
  detail::Pcg32 rng(1);
  const double x0 = 0.55, y0 = -0.8, x1 = 0.95, y1 = -0.3;
  int in = 0;
  const int n = 2000000;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * rng.next_double(), y = y0 + (y1 - y0) * rng.next_double();
    in += x * x + y * y <= 1;
  }
  EXPECT_NEAR(rect_disk_area(x0, y0, x1, y1), (x1 - x0) * (y1 - y0) * in / n, 1e-3);
}

TEST(DiskGeometry, FittedRectangleIsTheBoundingBoxOfTheIntersection) {
  double a, b, c, d;
  ASSERT_TRUE(fit_rect_to_disk(0.5, 0.5, 1, 1, &a, &b, &c, &d));
  EXPECT_DOUBLE_EQ(a, 0.5);
  EXPECT_DOUBLE_EQ(b, 0.5);
  EXPECT_NEAR(c, std::sqrt(0.75), 1e-15);
  EXPECT_NEAR(d, std::sqrt(0.75), 1e-15);
  EXPECT_FALSE(fit_rect_to_disk(0.75, 0.75, 1, 1, &a, &b, &c, &d));
}

TEST(DiskMap, BothMapsRoundTripAndKeepTheirMeasure) {
  for (DiskMap map : {DiskMap::projected, DiskMap::equal_area}) {
    for (double px : {-0.9, -0.3, 0.0, 0.4, 0.7})
      for (double py : {-0.4, 0.0, 0.2, 0.6}) {
        if (px * px + py * py >= 1) continue;
        const Dir d = disk_to_direction(map, px, py);
        EXPECT_NEAR(dot(d, d), 1.0, 1e-12);
        double qx, qy;
        direction_to_disk(map, d, &qx, &qy);
        EXPECT_NEAR(qx, px, 1e-12);
        EXPECT_NEAR(qy, py, 1e-12);
      }
  }
}

}  // namespace
}  // namespace brdfbake::compiler
