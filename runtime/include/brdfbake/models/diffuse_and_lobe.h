// The coefficients [kd, ks, n] of a diffuse term plus one lobe of exponent n, which Blinn,
// Lewis and Phong share: f is affine in kd and ks taken together (see Channels in models.h),
// and n ≥ 0 (a whole n up to 4096 is raised by squarings, LobePower).
#pragma once
#include <cstddef>
#include "brdfbake/models/elementary.h"

namespace brdfbake::models {

struct DiffuseAndLobe {
  static constexpr std::size_t kCoefficients = 3;
  static constexpr unsigned kLinearCoefficients = 0b11;
  double kd = 0.5, ks = 0.5, n = 100;
  LobePower power;  // r^n

  bool load(const double* c) {
    kd = c[0], ks = c[1], n = c[2];
    power.set(n);
    return n >= 0;
  }
};

}  // namespace brdfbake::models
