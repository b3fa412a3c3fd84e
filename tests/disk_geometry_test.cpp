#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/random.h"
#include "image/disk_geometry.h"
#include "test_support.h"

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

// The rectangle a leaf stores, computed in integers (fb::disk_rect, which the section filter
// predicts from the square), is the fitted rectangle of the square rounded outwards to the
// grid, for every square to depth 9 (349 525 of them), and a one-step sliver in the corner of
// a square the disk misses.
TEST(DiskGeometry, TheIntegerLeafRectangleIsTheFittedRectangleOnTheGrid) {
  std::size_t in_disk = 0, slivers = 0;
  for (int depth = 0; depth <= 9; ++depth) {
    const std::uint32_t count = 1u << depth;
    const double size = 2.0 / count;
    for (std::uint32_t iy = 0; iy < count; ++iy)
      for (std::uint32_t ix = 0; ix < count; ++ix) {
        std::uint16_t x0, y0, w, h;
        fb::disk_rect(depth, ix, iy, &x0, &y0, &w, &h);
        const double cx = -1 + ix * size, cy = -1 + iy * size;
        double fx0, fy0, fx1, fy1;
        std::uint16_t ex0, ey0, ew, eh;
        if (fit_rect_to_disk(cx, cy, cx + size, cy + size, &fx0, &fy0, &fx1, &fy1)) {
          test::encode_span(fx0, fx1, cx, cx + size, &ex0, &ew);
          test::encode_span(fy0, fy1, cy, cy + size, &ey0, &eh);
          ++in_disk;
        } else {
          ex0 = static_cast<std::uint16_t>((cx + 1) / fb::kRectQuantum), ey0 = static_cast<std::uint16_t>((cy + 1) / fb::kRectQuantum);
          ew = eh = 0;
          ++slivers;
        }
        ASSERT_EQ(x0, ex0) << depth << " " << ix << " " << iy;
        ASSERT_EQ(y0, ey0) << depth << " " << ix << " " << iy;
        ASSERT_EQ(w, ew) << depth << " " << ix << " " << iy;
        ASSERT_EQ(h, eh) << depth << " " << ix << " " << iy;
      }
  }
  EXPECT_GT(in_disk, 250000u);
  EXPECT_GT(slivers, 50000u);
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
