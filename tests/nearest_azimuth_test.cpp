// The nearest stored azimuth without an angle (runtime/src/nearest_azimuth.h), against the
// angle itself: for a material symmetric under a half turn and a mirror about its axis at
// `origin`, the azimuth relative to the axis, reduced to [0, π) and folded onto [0, π/2] by the
// mirror, is nearest to slice round(α / Δ); the mirror is taken exactly where the reduced angle
// exceeds π/2. Directions within 1e-9 rad of a midpoint or of the fold may go either way.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/random.h"
#include "brdfbake/vec.h"
#include "nearest_azimuth.h"

namespace brdfbake::test {
namespace {

TEST(NearestAzimuth, IsTheStoredAzimuthNearestTheDirectionsAndMirrorsPastTheQuarterTurn) {
  detail::Pcg32 rng(12);
  for (const double origin : {0.0, 0.3, -1.2, 2.0}) {
    for (const int stored : {2, 3, 5, 9, 17, 33}) {
      detail::NearestAzimuth nearest;
      nearest.build(origin, stored);
      const double step = (kPi / 2) / (stored - 1);
      int checked = 0, mirrored_count = 0;
      for (int i = 0; i < 40000; ++i) {
        // Uniform azimuths, and ones right next to the midpoints, the axis and its normal.
        double rel = rng.next_double() * 2 * kPi;
        if (i % 4 == 1) rel = (std::floor(rng.next_double() * (stored - 1)) + 0.5) * step + (rng.next_double() - 0.5) * 1e-7;
        if (i % 8 == 3) rel = std::floor(rng.next_double() * 4) * kPi / 2 + (rng.next_double() - 0.5) * 1e-7;
        const double r = 0.05 + rng.next_double();  // any length
        const double x = r * std::cos(origin + rel), y = r * std::sin(origin + rel);
        double reduced = std::fmod(rel, kPi);
        if (reduced < 0) reduced += kPi;
        const double folded = reduced > kPi / 2 ? kPi - reduced : reduced;
        const double exact = folded / step;
        if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-9 / step) continue;  // on a midpoint
        if (std::fabs(reduced - kPi / 2) < 1e-9 || reduced < 1e-9 || kPi - reduced < 1e-9) continue;  // on a fold
        bool mirrored = false;
        ASSERT_EQ(nearest(x, y, &mirrored), static_cast<int>(std::lround(exact))) << origin << " " << stored << " " << rel;
        ASSERT_EQ(mirrored, reduced > kPi / 2) << origin << " " << stored << " " << rel;
        mirrored_count += mirrored;
        ++checked;
      }
      EXPECT_GT(checked, 39000) << stored;
      EXPECT_GT(mirrored_count, checked / 3) << stored;  // both halves seen
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
