// Adaptive Gauss–Kronrod (7, 15) quadrature with global bisection (QUADPACK's QAG scheme):
// the panel with the largest error estimate |K15 − G7| is halved until the estimates sum to
// the tolerance. The estimate is the error of the 7-point rule while the 15-point value is
// kept, so it is pessimistic where f is smooth and honest where it is not (a narrow crest at
// a panel end draws the bisection towards it). Offline only: the bake's albedo rules.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace brdfbake::compiler {

// Nodes ±x_k (x_7 = 0) and weights on [−1, 1]; the odd k are the 7-point Gauss–Legendre nodes.
inline constexpr double kKronrod15Nodes[8] = {0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                                              0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                                              0.207784955007898468, 0.0};
inline constexpr double kKronrod15Weights[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                                0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                                0.204432940075298892, 0.209482141084727828};
inline constexpr double kGauss7Weights[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                                             0.417959183673469388};  // at x_1, x_3, x_5, x_7

struct KronrodPanel {
  double a, b, value, error;
};

// K15 on [a, b] with its error estimate; 15 evaluations of f.
template <class F>
KronrodPanel kronrod_panel(F& f, double a, double b) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  const double centre = f(mid);
  double kronrod = kKronrod15Weights[7] * centre, gauss = kGauss7Weights[3] * centre;
  for (int k = 0; k < 7; ++k) {
    const double pair = f(mid - half * kKronrod15Nodes[k]) + f(mid + half * kKronrod15Nodes[k]);
    kronrod += kKronrod15Weights[k] * pair;
    if (k % 2 == 1) gauss += kGauss7Weights[k / 2] * pair;
  }
  return {a, b, kronrod * half, std::fabs(kronrod - gauss) * half};
}

// ∫_a^b f to an absolute error estimate of `tolerance`, from `first` equal panels (a floor
// on the resolution: a kink between a panel's outermost node and its end is invisible to its
// estimate) to at most kMaxPanels.
template <class F>
double adaptive_kronrod(F&& f, double a, double b, double tolerance, int first = 1) {
  constexpr int kMaxPanels = 128;
  std::array<KronrodPanel, kMaxPanels> panels;
  int count = std::clamp(first, 1, kMaxPanels / 2);
  for (int i = 0; i < count; ++i) panels[i] = kronrod_panel(f, a + (b - a) * i / count, a + (b - a) * (i + 1) / count);
  while (count < kMaxPanels) {
    int worst = 0;
    double error = 0;
    for (int i = 0; i < count; ++i) {
      error += panels[i].error;
      if (panels[i].error > panels[worst].error) worst = i;
    }
    if (!(error > tolerance)) break;
    const KronrodPanel p = panels[worst];
    const double mid = 0.5 * (p.a + p.b);
    if (!(mid > p.a && mid < p.b)) break;  // no room left to split: accept what there is
    panels[worst] = kronrod_panel(f, p.a, mid);
    panels[count++] = kronrod_panel(f, mid, p.b);
  }
  double value = 0;
  for (int i = 0; i < count; ++i) value += panels[i].value;
  return value;
}

// ∫_a^b f as two pieces split at `peak` (a ≤ peak ≤ b), each in s ∈ [0, 1] with x = peak ∓ L s²
// (L the piece's length), which crowds the nodes quadratically towards the peak: a feature of
// width w there becomes one of width ~sqrt(w / L) in s, which the rules resolve. `rule(g, L)`
// integrates g over [0, 1] for the piece of length L (pieces of zero length are skipped).
template <class F, class Rule>
double crowded_at(double a, double peak, double b, F&& f, Rule&& rule) {
  double total = 0;
  for (const double side : {-1.0, 1.0}) {
    const double length = side < 0 ? peak - a : b - peak;
    if (!(length > 1e-12)) continue;
    auto in_s = [&](double s) { return f(peak + side * length * s * s) * 2 * length * s; };
    total += rule(in_s, length);
  }
  return total;
}

}  // namespace brdfbake::compiler
