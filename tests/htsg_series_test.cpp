// HTSG's roughness series Σ_{m≥1} e^{−g} g^m/(m!·m) e^{−w/m}: the term-by-term sum (g < 25) and
// the every-s-th-term sum (g ≥ 25) against a brute-force sum of every term in long double.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/models/htsg.h"

namespace brdfbake::test {
namespace {

long double every_term(double g, double w) {
  long double sum = 0;  // terms more than 60 standard deviations below g are below e^−1800
  for (int m = std::max(1, int(g - 60 * std::sqrt(g))); m < 10000000; ++m) {
    const long double t = std::exp(-(long double)g + m * std::log((long double)g) - std::lgamma(m + 1.0L) - w / (long double)m) / m;
    sum += t;
    if (m > g + 60 * std::sqrt(g) + 100 && t < 1e-30L * sum) break;
  }
  return sum;
}

// Relative error of Htsg::series over g in [from, to) (steps of `factor`) and w = ratio · g².
double worst_error(double from, double to, std::initializer_list<double> ratios, double factor = 1.13) {
  double worst = 0;
  for (double g = from; g < to; g *= factor)
    for (double ratio : ratios) {
      const double w = ratio * g * g;
      if (w > 700 * g) continue;  // e^{−w/g} below 1e-300: no term is representable
      const long double exact = every_term(g, w);
      worst = std::max(worst, double(std::fabs((models::Htsg::series(g, w) - exact) / exact)));
    }
  return worst;
}

TEST(HtsgSeries, TermByTermSumKeepsItsStatedTolerance) {
  EXPECT_LT(worst_error(0.01, models::Htsg::kStrideFrom, {0.0, 0.01, 0.1, 1.0, 10.0, 100.0}), 2e-7);
}

TEST(HtsgSeries, StridedSumAgreesWithEveryTermAtAnyRoughness) {
  // Measured worst: 2.3e-9 (g = 25, w = 0); g up to 2·10⁴ is σ ≈ 9 µm at λ = 400 nm.
  EXPECT_LT(worst_error(models::Htsg::kStrideFrom, 2e4, {0.0, 1e-3, 0.01, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0}), 1e-8);
}

// The largest g valid parameters reach (σ = 10 µm at λ = 100 nm: g ≤ 1.6·10⁶), and w from 0
// to where every term underflows: the sum ends (it once ran forever when every term was 0).
TEST(HtsgSeries, ExtremeRoughnessAgreesAndEnds) {
  EXPECT_LT(worst_error(1e5, 2e6, {0.0, 1e-6, 1e-5, 1e-4, 3e-4}, 4.0), 1e-8);
  for (double g : {30.0, 1e3, 1e5, 1.6e6})
    for (double w_over_g : {200.0, 700.0, 800.0, 1e4, 1e6}) {
      const double s = models::Htsg::series(g, w_over_g * g);
      EXPECT_TRUE(std::isfinite(s) && s >= 0) << "g " << g << " w/g " << w_over_g;
    }
}

}  // namespace
}  // namespace brdfbake::test
