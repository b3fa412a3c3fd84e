// Lambert: f = albedo / π. Coefficients: [albedo].
#pragma once
#include <cstddef>
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Lambert {
  double albedo = 0.8;
  static constexpr std::size_t kCoefficients = 1;
  // f is affine in these coefficients taken together (albedo): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b1;
  bool load(const double* c) {
    albedo = c[0];
    return true;
  }
  double eval(const Dir& wi, const Dir& wo) const {
    return (wi.z > 0 && wo.z > 0) ? albedo * kInvPi : 0.0;
  }
};

}  // namespace brdfbake::models
