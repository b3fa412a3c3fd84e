#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/models/elementary.h"
#include "brdfbake/random.h"

namespace brdfbake::models {
namespace {

// Against std::pow over bases in (0, 1] (a lobe's cosine) and exponents 0…4096, within the
// documented ~e ulps (each squaring doubles the relative error); 0^0 = 1 like pow.
TEST(Elementary, WholePowerMatchesPow) {
  detail::Pcg32 rng(11);
  EXPECT_EQ(whole_power(0.0, 0), 1.0);
  EXPECT_EQ(whole_power(0.0, 5), 0.0);
  for (int k = 0; k < 20000; ++k) {
    const double x = rng.next_double() + 1e-300;
    const int e = k < 100 ? k : static_cast<int>(rng.next_u32() % 4097);
    const double expected = std::pow(x, e);
    if (expected < 1e-290) continue;  // subnormal results: relative error is meaningless
    ASSERT_NEAR(whole_power(x, e), expected, (e + 2) * 2.3e-16 * expected) << x << "^" << e;
  }
}

// The side-by-side form gives each value exactly what the one-at-a-time form gives, for any
// count up to 8 and through LobePower::apply (pow for a fractional exponent).
TEST(Elementary, PowersOfSeveralValuesMatchOneAtATime) {
  detail::Pcg32 rng(12);
  for (int k = 0; k < 2000; ++k) {
    const int e = static_cast<int>(rng.next_u32() % 4097), count = 1 + k % 8;
    double x[8], y[8];
    for (int q = 0; q < count; ++q) x[q] = y[q] = rng.next_double();
    whole_powers(x, count, e);
    for (int q = 0; q < count; ++q) ASSERT_EQ(x[q], whole_power(y[q], e)) << y[q] << "^" << e;
  }
  LobePower p;
  p.set(2.5);
  double x[3] = {0.25, 0.5, 0.0};
  p.apply(x, 3);
  EXPECT_EQ(x[0], std::pow(0.25, 2.5));
  EXPECT_EQ(x[1], std::pow(0.5, 2.5));
  EXPECT_EQ(x[2], 0.0);
}

// The per-call choice (Lafortune's borrowed lobes) is the one LobePower makes once.
TEST(Elementary, PerCallPowerChoosesAsLobePowerDoes) {
  EXPECT_EQ(lobe_power(0.7, 20), whole_power(0.7, 20));
  EXPECT_EQ(lobe_power(0.7, 0), 1.0);
  EXPECT_EQ(lobe_power(0.7, 2.5), std::pow(0.7, 2.5));
  EXPECT_EQ(lobe_power(0.999, 1e5), std::pow(0.999, 1e5));
  EXPECT_EQ(whole_exponent(4096), 4096);
  EXPECT_EQ(whole_exponent(4097), -1);
  EXPECT_EQ(whole_exponent(-1), -1);
  EXPECT_EQ(whole_exponent(NAN), -1);
}

// Squaring for whole exponents up to 4096, pow for the rest (fractional, larger).
TEST(Elementary, LobePowerSquaresWholeExponentsOnly) {
  LobePower p;
  p.set(50);
  EXPECT_EQ(p.whole, 50);
  EXPECT_EQ(p(0.9), whole_power(0.9, 50));
  for (const double n : {50.5, 1e4, 0.25}) {
    p.set(n);
    EXPECT_EQ(p.whole, -1) << n;
    EXPECT_EQ(p(0.9), std::pow(0.9, n)) << n;
  }
}

// Within 2e-15 of std::cos on the Taylor range, 3e-14 out to 3.2 (two doublings), equal to it
// beyond, NaN for NaN.
TEST(Elementary, CosWithinPiMatchesCos) {
  for (int k = -8000; k <= 8000; ++k) {
    const double x = k * 0.0004;  // [−3.2, 3.2]
    ASSERT_NEAR(cos_within_pi(x), std::cos(x), std::fabs(x) <= 0.8 ? 2e-15 : 3e-14) << x;
  }
  for (const double x : {3.2000001, -3.3, 7.0, -100.0}) EXPECT_EQ(cos_within_pi(x), std::cos(x)) << x;
  EXPECT_TRUE(std::isnan(cos_within_pi(std::nan(""))));
}

// Against std::exp over [−708, 0] (random and the range's ends), within 1e-15 relative: a few
// ulps, where a wrong table entry or reduction constant would be off by far more.
TEST(Elementary, ExpOfNonPositiveArgumentsMatchesExp) {
  detail::Pcg32 rng(11);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? -708 * rng.next_double() : -rng.next_double();
    worst = std::max(worst, std::fabs(exp_nonpositive(x) - std::exp(x)) / std::exp(x));
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(exp_nonpositive(0.0), 1.0);
  EXPECT_NEAR(exp_nonpositive(-708.0), std::exp(-708.0), 1e-15 * std::exp(-708.0));
  EXPECT_EQ(exp_nonpositive(-709.0), 0.0);  // below the normal range
  EXPECT_EQ(exp_nonpositive(-INFINITY), 0.0);
  EXPECT_TRUE(std::isnan(exp_nonpositive(std::nan(""))));
}

// Bit for bit std::exp wherever that is not 0: through the subnormal range down to where e^x
// rounds to 0 (−745.13), and across the cut at −746 (a cut at −708 would lose the subnormals).
TEST(Elementary, ExpOrZeroIsExpBitForBit) {
  detail::Pcg32 rng(12);
  for (int i = 0; i < 100000; ++i) {
    const double x = i % 2 ? -760 * rng.next_double() : -700 - 50 * rng.next_double();
    ASSERT_EQ(exp_or_zero(x), std::exp(x)) << x;
  }
  EXPECT_GT(exp_or_zero(-745.0), 0.0);  // the smallest subnormal
  EXPECT_EQ(exp_or_zero(-745.0), std::exp(-745.0));
  EXPECT_EQ(exp_or_zero(-746.5), 0.0);
  EXPECT_EQ(exp_or_zero(-INFINITY), 0.0);
  EXPECT_EQ(exp_or_zero(0.0), 1.0);
}

}  // namespace
}  // namespace brdfbake::models
