// Adaptive Gauss–Kronrod (7, 15): one panel is exact for polynomials up to degree 22, the
// estimate |K15 − G7| is zero up to degree 13 and not beyond, and bisection reaches the
// tolerance on an endpoint singularity and on a kink.
#include <gtest/gtest.h>

#include <cmath>

#include "albedo/gauss_kronrod.h"

namespace brdfbake::test {
namespace {

TEST(GaussKronrod, OnePanelIsExactForPolynomialsUpToDegree22) {
  for (int degree = 0; degree <= 22; ++degree) {
    auto f = [degree](double x) { return (degree + 1) * std::pow(x, degree); };  // ∫_0^1 = 1
    const compiler::KronrodPanel p = compiler::kronrod_panel(f, 0.0, 1.0);
    EXPECT_NEAR(p.value, 1.0, 1e-14) << degree;
    if (degree <= 13) EXPECT_NEAR(p.error, 0.0, 1e-14) << degree;
    else EXPECT_GT(p.error, 1e-12) << degree;  // beyond the 7-point rule: the estimate sees it
  }
}

TEST(GaussKronrod, BisectionReachesTheToleranceAtASingularityAndAKink) {
  int calls = 0;
  auto root = [&](double x) { ++calls; return std::sqrt(x); };  // ∫_0^1 = 2/3
  EXPECT_NEAR(compiler::adaptive_kronrod(root, 0.0, 1.0, 1e-10), 2.0 / 3.0, 1e-10);
  EXPECT_GT(calls, 15);  // one panel is not enough: it had to split
  auto kink = [](double x) { return std::fabs(x - 0.3); };  // ∫_0^1 = (0.09 + 0.49)/2
  EXPECT_NEAR(compiler::adaptive_kronrod(kink, 0.0, 1.0, 1e-12), 0.29, 1e-12);
}

TEST(GaussKronrod, FirstPanelsSeeAKinkOnePanelMisses) {
  // A kink 2e-3 from the end lies beyond a single panel's outermost node (0.0043 of the
  // length from each end): f is 0 at every node, the estimate 0, the value 0. Four first
  // panels put a node past it, and bisection follows.
  auto f = [](double x) { return std::max(0.0, x - 0.998); };  // ∫_0^1 = 2e-6
  EXPECT_EQ(compiler::adaptive_kronrod(f, 0.0, 1.0, 1e-13, 1), 0.0);
  EXPECT_NEAR(compiler::adaptive_kronrod(f, 0.0, 1.0, 1e-13, 4), 2e-6, 1e-13);
}

}  // namespace
}  // namespace brdfbake::test
