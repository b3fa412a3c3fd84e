// The nearest baked elevation without an angle: for any slice count and direction it is the
// slice k = round(θ / Δ) (the last one beyond it), except within 1e-9 rad of a midpoint,
// where either neighbour is right.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/random.h"
#include "brdfbake/vec.h"
#include "nearest_elevation.h"

namespace brdfbake::test {
namespace {

TEST(NearestElevation, IsTheSliceNearestTheDirectionsElevation) {
  detail::Pcg32 rng(11);
  for (int slices : {1, 2, 3, 30, 60, 90, 91, 500, 1024}) {
    detail::NearestElevation nearest;
    nearest.build(slices);
    const double step = (kPi / 2) / slices;
    int checked = 0;
    for (int i = 0; i < 200000; ++i) {
      // Uniform θ, plus θ right next to every midpoint and at 0, 45° and 90°.
      double theta = rng.next_double() * kPi / 2;
      if (i % 4 == 1) theta = (std::floor(rng.next_double() * slices) + 0.5) * step + (rng.next_double() - 0.5) * 1e-7;
      if (i == 2) theta = 0;
      if (i == 3) theta = kPi / 4;
      if (i == 5) theta = kPi / 2 - 1e-12;
      theta = std::clamp(theta, 0.0, kPi / 2);
      const double phi = rng.next_double() * 2 * kPi;
      const double x = std::sin(theta) * std::cos(phi), y = std::sin(theta) * std::sin(phi), z = std::cos(theta);
      const double exact = theta / step;
      if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-9 / step) continue;  // on a midpoint
      const int expected = std::min(static_cast<int>(std::lround(exact)), slices - 1);
      ASSERT_EQ(nearest(x, y, z), expected) << slices << " slices, θ = " << theta;
      ++checked;
    }
    EXPECT_GT(checked, 190000) << slices;
  }
}

}  // namespace
}  // namespace brdfbake::test
