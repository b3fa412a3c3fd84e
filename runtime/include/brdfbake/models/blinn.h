// Blinn 1977, normalised Blinn–Phong: f = kd/π + ks (n+8)/(8π) (n·h)^n, h = normalize(wi+wo).
// Coefficients: [kd, ks, n].
#pragma once
#include <cstddef>
#include <cmath>
#include "brdfbake/models/elementary.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Blinn {
  double kd = 0.5, ks = 0.5, n = 100;
  LobePower power;
  static constexpr std::size_t kCoefficients = 3;
  // f is affine in these coefficients taken together (kd, ks): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b11;
  bool load(const double* c) {
    kd = c[0], ks = c[1], n = c[2];
    power.set(n);
    return n >= 0;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double ch = normalize(wi + wo).z;
    return kd * kInvPi + ks * (n + 8) / (8 * kPi) * power(ch);
  }
};

}  // namespace brdfbake::models
