// Two elementary functions cheaper than libm's where lobe models call them most: inside the
// quadrature of Poulin–Fournier's arc, cos and pow were ~70 % of an evaluation.
#pragma once
#include <cmath>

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

// cos x by its Taylor series through x¹⁴ where |x| ≤ 0.8 (remainder ≤ 0.8¹⁶/16! < 1.4e-15;
// cos x ≥ 0.69 there), std::cos beyond.
inline double cos_near_zero(double x) {
  if (!(std::fabs(x) <= 0.8)) return std::cos(x);
  const double y = x * x;
  return 1 + y * (-1.0 / 2 + y * (1.0 / 24 + y * (-1.0 / 720 + y * (1.0 / 40320 + y * (-1.0 / 3628800 + y * (1.0 / 479001600 - y / 87178291200.0))))));
}

}  // namespace brdfbake::models
