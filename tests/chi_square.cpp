#include "chi_square.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace brdfbake::test {
namespace {

constexpr int kCosBins = 41, kPhiBins = 81;  // odd, "to prevent issues at sharp boundaries"
constexpr int kSub = 8;                      // midpoint sub-grid per cell for the expected counts

// Regularised lower incomplete gamma P(a, x): series for x < a + 1, continued fraction above.
double regularized_gamma_p(double a, double x) {
  if (x <= 0) return 0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Lentz's continued fraction for Q(a, x).
  double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::fabs(c) < 1e-300) c = 1e-300;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < 1e-15) break;
  }
  return 1 - std::exp(log_prefix) * h;
}

int cell_of(const Vec3& w) {
  const double z = std::clamp(double(w.z), 0.0, 1.0);
  double phi = std::atan2(double(w.y), double(w.x));
  if (phi < 0) phi += 2 * kPi;
  const int iz = std::min(int(z * kCosBins), kCosBins - 1);
  const int ip = std::min(int(phi / (2 * kPi) * kPhiBins), kPhiBins - 1);
  return iz * kPhiBins + ip;
}

}  // namespace

double chi_square_upper_tail(double x, int dof) { return 1 - regularized_gamma_p(0.5 * dof, 0.5 * x); }

double sidak(double alpha, int tests) { return 1 - std::pow(1 - alpha, 1.0 / tests); }

ChiSquareResult chi_square(const std::vector<Vec3>& directions, const std::function<double(const Vec3&)>& pdf) {
  const int cells = kCosBins * kPhiBins;
  std::vector<double> observed(cells, 0), expected(cells, 0);
  for (const Vec3& w : directions) observed[cell_of(w)] += 1;

  // dω = d(cos θ) dφ: the cells have equal solid angle 2π / cells.
  const double dz = 1.0 / kCosBins, dphi = 2 * kPi / kPhiBins;
  ChiSquareResult r;
  for (int iz = 0; iz < kCosBins; ++iz)
    for (int ip = 0; ip < kPhiBins; ++ip) {
      double sum = 0;
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const double z = (iz + (a + 0.5) / kSub) * dz, phi = (ip + (b + 0.5) / kSub) * dphi;
          const double s = std::sqrt(std::max(0.0, 1 - z * z));
          sum += pdf(Vec3{float(s * std::cos(phi)), float(s * std::sin(phi)), float(z)});
        }
      const double integral = sum * dz * dphi / (kSub * kSub);
      expected[iz * kPhiBins + ip] = integral * double(directions.size());
      r.pdf_integral += integral;
    }

  std::vector<int> order(cells);
  for (int i = 0; i < cells; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
  double pooled_e = 0, pooled_o = 0;
  int used = 0;
  for (int i : order) {
    if (expected[i] == 0) {
      if (observed[i] > double(directions.size()) * 1e-5) r.outside += std::uint64_t(observed[i]);
      continue;
    }
    if (expected[i] < 5) {
      pooled_e += expected[i];
      pooled_o += observed[i];
      if (pooled_e >= 5) {
        r.statistic += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        ++used;
        pooled_e = pooled_o = 0;
      }
      continue;
    }
    r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++used;
  }
  if (pooled_e > 0) {
    r.statistic += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++used;
  }
  r.dof = used - 1;
  r.p_value = r.dof > 0 ? chi_square_upper_tail(r.statistic, r.dof) : 0;
  std::ostringstream s;
  s << "chi2 = " << r.statistic << ", dof = " << r.dof << ", p = " << r.p_value << ", ∫pdf = " << r.pdf_integral
    << ", samples in zero-pdf cells = " << r.outside;
  r.detail = s.str();
  return r;
}

}  // namespace brdfbake::test
