#include "cross_section_kinks.h"

namespace brdfbake::compiler {
namespace {

constexpr int kRegimeSteps = 512;

}  // namespace

std::vector<double> cross_section_kinks(const BrdfModel& brdf, const BrdfModel::Incident& incident, double from, double to) {
  std::vector<double> kinks;
  auto regime = [&](double psi) { return brdf.cross_section_regime(psi, incident); };
  double at = from;
  unsigned code = regime(at);
  for (int k = 1; k <= kRegimeSteps; ++k) {
    const double next = from + (to - from) * k / kRegimeSteps;
    const unsigned next_code = regime(next);
    while (next_code != code) {  // several changes within a step: one by one, left to right
      double a = at, b = next;
      while (b - a > 1e-13) {
        const double mid = 0.5 * (a + b);
        (regime(mid) == code ? a : b) = mid;
      }
      kinks.push_back(0.5 * (a + b));
      at = b, code = regime(b);
    }
    at = next;
  }
  return kinks;
}

}  // namespace brdfbake::compiler
