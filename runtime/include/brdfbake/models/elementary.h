// Powers, cosines and exponentials cheaper than libm's where models call them most: pow was
// the bulk of a Phong-type lobe's evaluation, inside the quadrature of Poulin–Fournier's arc
// cos and pow were ~70 % of an evaluation, and exp ~40 % of HTSG's.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace brdfbake::models {

// x^e for a whole exponent e ≥ 0 by squaring: at most 2 log2(e) products (a lobe exponent like
// 50 costs 8 instead of a log and an exp). Squaring doubles a relative error, so the result is
// within ~e ulps of the true power (≤ 5e-13 relative for e ≤ 4096; pow: < 1 ulp).
inline double whole_power(double x, int e) {
  double result = 1;
  for (; e > 0; e >>= 1, x *= x)
    if (e & 1) result *= x;
  return result;
}

// x[k]^e for k < count ≤ 8, each exactly as whole_power computes it: the bits of e outermost,
// so the products run across the values side by side (no branch per value, and vectorisable)
// rather than one value's chain of squarings after another.
inline void whole_powers(double* x, int count, int e) {
  double result[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  for (; e > 0; e >>= 1) {
    if (e & 1)
      for (int k = 0; k < count; ++k) result[k] *= x[k];
    for (int k = 0; k < count; ++k) x[k] *= x[k];
  }
  for (int k = 0; k < count; ++k) x[k] = result[k];
}

// n as the whole exponent whole_power takes when it is one from 0 to 4096 (the usual lobe
// exponents), else −1: std::pow's case.
constexpr int kMaxWholeExponent = 4096;
inline int whole_exponent(double n) { return n >= 0 && n <= kMaxWholeExponent && n == std::floor(n) ? static_cast<int>(n) : -1; }

// x^n, the choice made per call (for exponents not kept in a LobePower).
inline double lobe_power(double x, double n) {
  const int whole = whole_exponent(n);
  return whole >= 0 ? whole_power(x, whole) : std::pow(x, n);
}

// x^n for an exponent fixed per material (a lobe's n), the choice made once.
struct LobePower {
  double n = 0;
  int whole = -1;
  void set(double exponent) { n = exponent, whole = whole_exponent(n); }
  double operator()(double x) const { return whole >= 0 ? whole_power(x, whole) : std::pow(x, n); }
  // x[k] = x[k]^n for k < count ≤ 8 (a quadrature's nodes).
  void apply(double* x, int count) const {
    if (whole >= 0) return whole_powers(x, count, whole);
    for (int k = 0; k < count; ++k) x[k] = std::pow(x[k], n);
  }
};

// cos x without libm for |x| ≤ 3.2 (a lobe's nodes, |x| ≤ π): the Taylor series through x¹⁴
// of x/4 (|x/4| ≤ 0.8: remainder ≤ 0.8¹⁶/16! < 1.4e-15), then two doublings
// cos x = 2 cos²(x/2) − 1, each of which at most quadruples an absolute error (< 3e-14 in
// all). Always both doublings: choosing by |x| mispredicted (the Lambert part's arguments
// vary per evaluation), and a fixed sequence lets a quadrature's nodes run side by side
// (cos_doubled_twice, vectorised). Every coefficient is a constant multiplier (a division by
// 14! was 7 % of Poulin–Fournier's evaluation time), and both are always inlined: once a lobe
// rule's loops unrolled, GCC called them out of line at every node (docs/performance.md).
[[gnu::always_inline]] inline double cos_doubled_twice(double x) {  // |x| ≤ 3.2, unchecked
  const double h = 0.25 * x, y = h * h;
  const double c = 1 + y * (-1.0 / 2 + y * (1.0 / 24 + y * (-1.0 / 720 + y * (1.0 / 40320 + y * (-1.0 / 3628800 + y * (1.0 / 479001600 - y * (1.0 / 87178291200.0)))))));
  const double half = 2 * c * c - 1;
  return 2 * half * half - 1;
}
// The same with std::cos for larger |x| and NaN.
[[gnu::always_inline]] inline double cos_within_pi(double x) { return std::fabs(x) <= 3.2 ? cos_doubled_twice(x) : std::cos(x); }

// std::exp(x) bit for bit, but 0 without a call below −746, where e^x rounds to 0 anyway and
// libm takes its underflow path (errno, a second call): a glossy lobe's far tail, which is
// many of a slice's directions (docs/performance.md).
inline double exp_or_zero(double x) { return x < -746.0 ? 0.0 : std::exp(x); }

// e^x for x ≤ 0, inline and without errno, overflow or NaN-to-0 handling (0 below −708,
// where e^x leaves the normal range; NaN stays NaN): HTSG's series takes ~20 exponentials an
// evaluation, and libm's exp, called, was ~40 % of its time. e^x = 2^k · 2^(j/64) · e^r with
// n = 64k + j the integer nearest to 64x/ln 2 and |r| ≤ ln 2/128; 2^(j/64) from a table,
// e^r by its Taylor series through r⁵ (remainder < 4e-17). Within a few ulps of std::exp.
inline double exp_nonpositive(double x) {
  static const std::array<double, 64> powers = [] {
    std::array<double, 64> t{};
    for (int j = 0; j < 64; ++j) t[std::size_t(j)] = std::exp2(j / 64.0);
    return t;
  }();
  if (!(x >= -708)) return x != x ? x : 0.0;  // NaN stays NaN, and never reaches the integer conversion
  constexpr double kScale = 64 / 0.69314718055994530942;            // 64 / ln 2
  // ln 2 / 64 in two parts, the first with 32 bits so that n · kStepHi is exact (|n| < 2^21)
  constexpr double kStepHi = 0x1.62e42fee00000p-7, kStepLo = 0x1.a39ef35793c76p-39;
  constexpr double kRound = 0x1.8p52;  // adding it rounds to an integer (|64x/ln 2| < 2^51)
  const double n = (x * kScale + kRound) - kRound;
  const double r = (x - n * kStepHi) - n * kStepLo;
  const auto whole = static_cast<std::int64_t>(n);
  const std::int64_t k = whole >> 6;  // floor(n / 64), also for negative n
  const double p = 1 + r * (1 + r * (0.5 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120)))));
  const std::uint64_t bits = std::uint64_t(k + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return powers[std::size_t(whole & 63)] * p * scale;
}

}  // namespace brdfbake::models
