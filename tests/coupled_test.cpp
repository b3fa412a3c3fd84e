// The coupled model's albedo table: E(c), the specular part's directional albedo, is tabulated at
// 33 nodes in t = sqrt(c) and read by a C¹ cubic. Against E computed directly at 4000 cosines it
// is close where it matters (c·|error|, the cosine-weighted share); its slope is continuous at
// the nodes (the linear table in c kinked f at each, and the albedo quadrature chased the
// kinks); and the stored Ē is the cosine-weighted mean of the table as eval reads it.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/models/coupled.h"

namespace brdfbake::test {
namespace {

using models::Coupled;

struct Surface {
  double f0, roughness;
};
constexpr Surface kSurfaces[] = {{0.05, 0.2}, {0.04, 0.03}, {1.0, 0.05}, {0.5, 0.8}, {0.9, 0.01}};

TEST(Coupled, ItsAlbedoTableFollowsTheSpecularAlbedo) {
  for (const Surface& s : kSurfaces) {
    double table[1 + Coupled::kTable];
    Coupled::tabulate(s.f0, s.roughness, table);
    double worst = 0;
    for (int k = 1; k < 500; ++k) {
      const double c = k / 500.0;
      const double read = Coupled::interpolate(table + 1, std::sqrt(c));
      worst = std::max(worst, c * std::fabs(read - Coupled::specular_albedo(s.f0, s.roughness, c)));
    }
    // 2e-5 measured at most (the linear table in c: up to 1.6e-3).
    EXPECT_LT(worst, 3e-5) << "f0 " << s.f0 << " roughness " << s.roughness;
  }
}

TEST(Coupled, ItsAlbedoTableHasNoKinkAtItsNodes) {
  for (const Surface& s : kSurfaces) {
    double table[1 + Coupled::kTable];
    Coupled::tabulate(s.f0, s.roughness, table);
    auto e = [&](double t) { return Coupled::interpolate(table + 1, t); };
    constexpr double h = 1e-7;
    for (int j = 1; j + 1 < Coupled::kTable; ++j) {
      const double t = double(j) / (Coupled::kTable - 1);
      const double left = (e(t) - e(t - h)) / h, right = (e(t + h) - e(t)) / h;
      const double jump = std::fabs(table[2 + j] - 2 * table[1 + j] + table[j]) * (Coupled::kTable - 1);  // a linear table's slope jump
      EXPECT_LT(std::fabs(left - right), 1e-3 * jump + 1e-6) << "f0 " << s.f0 << " node " << j;
    }
  }
}

TEST(Coupled, ItsMeanAlbedoIsTheCosineWeightedMeanOfTheTable) {
  for (const Surface& s : kSurfaces) {
    double table[1 + Coupled::kTable];
    Coupled::tabulate(s.f0, s.roughness, table);
    constexpr int kN = 200000;
    double mean = 0;  // 2 ∫ E(c) c dc by midpoints in c
    for (int k = 0; k < kN; ++k) {
      const double c = (k + 0.5) / kN;
      mean += 2 * Coupled::interpolate(table + 1, std::sqrt(c)) * c / kN;
    }
    EXPECT_NEAR(table[0], mean, 1e-8) << "f0 " << s.f0 << " roughness " << s.roughness;
  }
}

}  // namespace
}  // namespace brdfbake::test
