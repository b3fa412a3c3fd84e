// Lewis 1993, normalised Phong: f = kd/π + ks (n+2)/(2π) max(0, reflect(wo)·wi)^n.
// Coefficients: [kd, ks, n].
#pragma once
#include <cmath>
#include "brdfbake/models/diffuse_and_lobe.h"
#include "brdfbake/models/elementary.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Lewis : DiffuseAndLobe {
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double c = dot(reflect_about_normal(wo), wi);
    const double lobe = c > 0 ? power(c) : 0.0;
    return kd * kInvPi + ks * (n + 2) / (2 * kPi) * lobe;
  }
};

}  // namespace brdfbake::models
