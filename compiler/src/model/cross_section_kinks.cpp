#include "model/cross_section_kinks.h"
#include "model/bake_model.h"

namespace brdfbake::compiler {
namespace {

constexpr int kRegimeSteps = 512;

// Where regime(ψ) changes in (from, to): every change seen between kRegimeSteps scan points,
// bisected to 1e-13, ascending.
template <class Regime>
std::vector<double> regime_changes(Regime&& regime, double from, double to) {
  std::vector<double> changes;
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
      changes.push_back(0.5 * (a + b));
      at = b, code = regime(b);
    }
    at = next;
  }
  return changes;
}

}  // namespace

std::vector<double> cross_section_kinks(const BrdfModel& brdf, const BrdfModel::Incident& incident, double from, double to) {
  return regime_changes([&](double psi) { return compiler::cross_section_regime(brdf, psi, incident); }, from, to);
}

std::vector<double> cross_section_lobe_steps(const BrdfModel& brdf, const BrdfModel::Incident& incident, double from, double to) {
  return regime_changes([&](double psi) { return compiler::cross_section_lobe_regime(brdf, psi, incident); }, from, to);
}

}  // namespace brdfbake::compiler
