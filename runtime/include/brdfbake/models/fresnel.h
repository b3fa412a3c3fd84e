// Fresnel reflectances shared by the models: Schlick's approximation, the unpolarised
// dielectric formula, and the unpolarised conductor formula for a complex index n − ik.
#pragma once
#include <cmath>
#include <cstddef>
#include <complex>

namespace brdfbake::models {

// F_s(f0, c) = f0 + (1 − f0)(1 − c)^5.
inline double fresnel_schlick(double f0, double c) {
  const double m = 1 - c, m2 = m * m;
  return f0 + (1 - f0) * m2 * m2 * m;
}

// Unpolarised Fresnel reflectance of a dielectric of relative index eta at cosine c.
inline double fresnel_dielectric(double c, double eta) {
  const double g2 = eta * eta - 1 + c * c;
  if (g2 <= 0) return 1.0;  // total internal reflection (eta < 1 only)
  const double g = std::sqrt(g2);
  const double a = (g - c) / (g + c);
  const double b = (c * (g + c) - 1) / (c * (g - c) + 1);
  return 0.5 * a * a * (1 + b * b);
}

// Unpolarised reflectance of an interface to index n − ik at cosine c (k = 0: a dielectric,
// with total internal reflection for n < 1). The average of |r_s|² and |r_p|².
inline double fresnel_complex(double c, double n, double k) {
  if (k == 0) return fresnel_dielectric(c, n);
  const std::complex<double> eta(n, -k);
  const double s2 = 1 - c * c;
  const std::complex<double> ct = std::sqrt(1.0 - s2 / (eta * eta));  // cos of the refracted angle
  const std::complex<double> rs = (c - eta * ct) / (c + eta * ct);
  const std::complex<double> rp = (eta * c - ct) / (eta * c + ct);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

}  // namespace brdfbake::models
