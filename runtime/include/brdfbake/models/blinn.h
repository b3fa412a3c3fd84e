// Blinn 1977, normalised Blinn–Phong: f = kd/π + ks (n+8)/(8π) (n·h)^n, h = normalize(wi+wo).
// Coefficients: [kd, ks, n].
#pragma once
#include <cmath>
#include "brdfbake/models/diffuse_and_lobe.h"
#include "brdfbake/models/elementary.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Blinn : DiffuseAndLobe {
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double ch = normalize(wi + wo).z;
    return kd * kInvPi + ks * (n + 8) / (8 * kPi) * power(ch);
  }
};

}  // namespace brdfbake::models
