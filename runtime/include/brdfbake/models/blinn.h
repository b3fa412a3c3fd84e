// Blinn 1977, Blinn–Phong: f = kd/π + ks (n+8)/(8π) (n·h)^n, h = normalize(wi+wo). The
// factor (n+8)/(8π) normalises it only approximately: with ks 1 the albedo reaches 1.018 at
// n 100 and 1.075 at n 10, so the model is not energy conserving.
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
