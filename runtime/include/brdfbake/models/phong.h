// Phong 1975, classic and un-normalised: f = kd/π + ks max(0, reflect(wo)·wi)^n.
// Not energy-conserving (kept as the paper has it). reflect(wo)·wi = wo·reflect(wi), so this
// form is reciprocal: wo and wi may swap.
// Coefficients: [kd, ks, n].
#pragma once
#include <cmath>
#include "brdfbake/models/diffuse_and_lobe.h"
#include "brdfbake/models/elementary.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct Phong : DiffuseAndLobe {
  double eval(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0) return 0.0;
    const double c = dot(reflect_about_normal(wo), wi);
    return kd * kInvPi + (c > 0 ? ks * power(c) : 0.0);
  }
};

}  // namespace brdfbake::models
