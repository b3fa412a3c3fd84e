#include "chi_square.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace brdfbake::test {
namespace {

constexpr int kCosBins = 41, kPhiBins = 81;  // odd, "to prevent issues at sharp boundaries"
constexpr int kPieces = 8;                   // each cell side starts as 8 adaptive Simpson pieces
constexpr double kAbsoluteTolerance = 4e-8;  // per cell: 0.002 expected samples at 5·10⁴ …
constexpr double kRelativeTolerance = 1e-4;  // … or 10⁻⁴ of the cell mass, whichever is larger
constexpr int kMaxDepth = 10;                // 1/8192 of a cell side

// Adaptive Simpson on [a, b] given f at a, (a+b)/2, b and the Simpson estimate `whole`.
template <class F>
double adaptive_simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole, double eps, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (depth >= kMaxDepth || std::fabs(delta) <= 15 * eps) return left + right + delta / 15;
  return adaptive_simpson(f, a, m, fa, flm, fm, left, 0.5 * eps, depth + 1) +
         adaptive_simpson(f, m, b, fm, frm, fb, right, 0.5 * eps, depth + 1);
}

// ∫_a^b f with the interval cut into kPieces, each refined where its estimate is unsettled:
// a lobe far narrower than a cell (exponents of 10⁴) is integrated as well as a smooth pdf.
template <class F>
double integrate_pieces(const F& f, double a, double b, double eps) {
  double sum = 0;
  const double h = (b - a) / kPieces;
  double fa = f(a);
  for (int k = 0; k < kPieces; ++k) {
    const double x0 = a + k * h, x1 = k + 1 == kPieces ? b : x0 + h;
    const double fm = f(0.5 * (x0 + x1)), fb = f(x1);
    sum += adaptive_simpson(f, x0, x1, fa, fm, fb, (x1 - x0) / 6 * (fa + 4 * fm + fb), eps / kPieces, 0);
    fa = fb;
  }
  return sum;
}

// The same over [a, b] cut first at `cuts` (any order, those outside ignored).
template <class F>
double integrate(const F& f, double a, double b, double eps, std::vector<double> cuts = {}) {
  cuts.erase(std::remove_if(cuts.begin(), cuts.end(), [&](double c) { return !(c > a && c < b); }), cuts.end());
  std::sort(cuts.begin(), cuts.end());
  cuts.insert(cuts.begin(), a);
  cuts.push_back(b);
  double sum = 0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) sum += integrate_pieces(f, cuts[k], cuts[k + 1], eps * (cuts[k + 1] - cuts[k]) / (b - a));
  return sum;
}

// Where crest k meets the azimuth φ: the cos θ of the direction there (wi·a = ρ cos(φ − φa) = c
// with ρ = sin θ), or −1 where it does not.
double crest_z(const Crest& k, double phi) {
  const double d = k.ax * std::cos(phi) + k.ay * std::sin(phi);
  if (!(std::fabs(d) > 1e-12)) return -1;
  if (k.c == 0) return -1;  // the crest is the azimuths φa ± π/2 (crest_azimuths), every θ
  const double rho = k.c / d;
  return rho >= 0 && rho <= 1 ? std::sqrt(1 - rho * rho) : -1;
}
// Whether crest k crosses the cell [z0, z1] × [p0, p1] or passes within kCrestMargin of it
// (wi·a − c, at 33 azimuths across it, on its upper and lower edges): its band is that wide,
// and where it passes the pole it crosses every azimuth of the top row without meeting most.
constexpr double kCrestMargin = 0.02;
bool near_crest(const Crest& k, double z0, double z1, double p0, double p1) {
  const double rho_top = std::sqrt(std::max(0.0, 1 - z1 * z1)), rho_bottom = std::sqrt(std::max(0.0, 1 - z0 * z0));
  double lowest = HUGE_VAL, highest = -HUGE_VAL;
  for (int a = 0; a <= 32; ++a) {
    const double phi = p0 + (p1 - p0) * a / 32, d = k.ax * std::cos(phi) + k.ay * std::sin(phi);
    for (const double rho : {rho_top, rho_bottom}) {
      const double s = rho * d - k.c;
      lowest = std::min(lowest, s), highest = std::max(highest, s);
    }
  }
  return (lowest <= 0 && highest >= 0) || std::min(std::fabs(lowest), std::fabs(highest)) < kCrestMargin;
}
// The azimuths where the crest is flattest in φ: its extremum of cos θ (φ = φa or φa + π) and
// where it meets the horizon (cos(φ − φa) = c): there the inner integrals change fastest.
std::vector<double> crest_azimuths(const Crest& k) {
  const double pa = std::atan2(k.ay, k.ax);
  std::vector<double> out = {pa, pa + kPi};
  if (std::fabs(k.c) <= 1) out.insert(out.end(), {pa + std::acos(k.c), pa - std::acos(k.c)});
  for (double& p : out) p = std::fmod(std::fmod(p, 2 * kPi) + 2 * kPi, 2 * kPi);
  return out;
}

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

ChiSquareResult chi_square(const std::vector<Vec3>& directions, const std::function<double(const Vec3&)>& pdf,
                           const std::vector<Crest>& crests, std::size_t drawn) {
  const double total = double(drawn > 0 ? drawn : directions.size());
  std::vector<double> azimuth_cuts;
  for (const Crest& k : crests)
    for (double p : crest_azimuths(k)) azimuth_cuts.push_back(p);
  const int cells = kCosBins * kPhiBins;
  std::vector<double> observed(cells, 0), expected(cells, 0);
  for (const Vec3& w : directions) observed[cell_of(w)] += 1;

  // dω = d(cos θ) dφ: the cells have equal solid angle 2π / cells.
  const double dz = 1.0 / kCosBins, dphi = 2 * kPi / kPhiBins;
  ChiSquareResult r;
  for (int iz = 0; iz < kCosBins; ++iz)
    for (int ip = 0; ip < kPhiBins; ++ip) {
      // ∫∫ pdf d(cos θ) dφ over the cell: an 8×8 midpoint rule where it is trustworthy, else
      // adaptive in φ of adaptive in cos θ, to a tolerance set from the cell's mass.
      const double z0 = iz * dz, z1 = (iz + 1) * dz, p0 = ip * dphi, p1 = (ip + 1) * dphi;
      auto at = [&](double z, double phi) {
        const double rho = std::sqrt(std::max(0.0, 1 - z * z));
        return pdf(Vec3{float(rho * std::cos(phi)), float(rho * std::sin(phi)), float(z)});
      };
      auto midpoint = [&](int n) {
        double sum = 0;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b) sum += at(z0 + (a + 0.5) * dz / n, p0 + (b + 0.5) * dphi / n);
        return sum * dz * dphi / (n * n);
      };
      const double fine = midpoint(kPieces), coarse = midpoint(kPieces / 2);
      const double eps = std::max(kAbsoluteTolerance, kRelativeTolerance * fine);
      // Refine where the two rules disagree, and where the samples say the midpoint rule
      // missed something (a lobe between its points): a real mismatch survives refinement.
      const double n = total, seen = observed[iz * kPhiBins + ip];
      const bool surprising = std::fabs(seen - fine * n) > 5 * std::sqrt(fine * n) + 5;
      bool crested = false;
      for (double p : azimuth_cuts) crested = crested || (p >= p0 - 0.25 * dphi && p <= p1 + 0.25 * dphi);
      for (const Crest& k : crests) crested = crested || near_crest(k, z0, z1, p0, p1);
      double integral = fine;
      if (std::fabs(fine - coarse) > eps || surprising || crested) {
        auto over_z = [&](double phi) {
          std::vector<double> cuts;
          for (const Crest& k : crests) cuts.push_back(crest_z(k, phi));
          return integrate([&](double z) { return at(z, phi); }, z0, z1, eps / dphi, cuts);
        };
        integral = integrate(over_z, p0, p1, eps, azimuth_cuts);
      }
      expected[iz * kPhiBins + ip] = integral * total;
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
