// Lambert: f = albedo / π. Coefficients: [albedo].
#pragma once
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Lambert {
  double albedo = 0.8;
  double eval(const Dir& wi, const Dir& wo) const {
    return (wi.z > 0 && wo.z > 0) ? albedo * kInvPi : 0.0;
  }
};

}  // namespace brdfbake::models
