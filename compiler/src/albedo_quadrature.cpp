#include "albedo_quadrature.h"

#include <algorithm>
#include <cmath>

namespace brdfbake::compiler {
namespace {

// 8-point Gauss–Legendre on [−1, 1].
constexpr double kNodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                              0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kWeights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
constexpr int kPanels = 48;       // panels in s: 384 radii
constexpr int kAzimuths = 384;

}  // namespace

double directional_albedo(const BrdfModel& brdf, const Dir& wo, std::uint64_t* evaluations) {
  // Azimuths crowd around the mirror azimuth φ_wo + π: at grazing wo a reflection lobe is
  // only ~cos θo wide there (Ward α = 0.1 at 88°: 0.007 rad). The circle map
  // φ = φc + 2 atan(crowd · tan(u/2)), u uniform, is smooth and periodic, so the trapezoid rule in u
  // keeps its spectral accuracy; it is 1/crowd times denser at φc. Each node carries dφ/du.
  const double crowd = std::clamp(2 * wo.z, 0.05, 1.0);
  const double centre = std::atan2(wo.y, wo.x) + kPi;
  double cos_phi[kAzimuths], sin_phi[kAzimuths], jacobian[kAzimuths];
  for (int j = 0; j < kAzimuths; ++j) {
    const double u = -kPi + (j + 0.5) * 2 * kPi / kAzimuths;
    const double tu = std::tan(0.5 * u);
    const double phi = centre + 2 * std::atan(crowd * tu);
    cos_phi[j] = std::cos(phi);
    sin_phi[j] = std::sin(phi);
    jacobian[j] = crowd * (1 + tu * tu) / (1 + crowd * crowd * tu * tu);
  }
  double total = 0;
  for (int p = 0; p < kPanels; ++p) {
    const double a = double(p) / kPanels, b = double(p + 1) / kPanels;
    for (int k = 0; k < 8; ++k) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * kNodes[k];
      const double z = t * t, r = std::sqrt(1 - z * z);
      double ring = 0;
      for (int j = 0; j < kAzimuths; ++j) ring += jacobian[j] * brdf.eval_luminance(Dir{r * cos_phi[j], r * sin_phi[j], z}, wo);
      total += 0.5 * (b - a) * kWeights[k] * 2 * t * z * ring * (2 * kPi / kAzimuths);
    }
  }
  *evaluations += std::uint64_t(kPanels) * 8 * kAzimuths;
  return total;
}

}  // namespace brdfbake::compiler
