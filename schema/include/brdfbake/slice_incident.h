// The incident direction a slice stands for, from the float angles the file stores: the bake
// and the runtime compute it with this one function, so both see the same wo bit for bit.
#pragma once

#include <cmath>

#include "brdfbake/vec.h"

namespace brdfbake::fb {

struct SliceIncident {
  double cos_phi = 1, sin_phi = 0;
  Dir wo;
};

// An azimuth within float rounding of a multiple of a quarter turn is that multiple exactly
// (float(π/2) has cos 4.4e-8): a slice at φ = 90° then has wo.x = 0 and is as exactly
// symmetric about x = 0 as one at φ = 0 is about y = 0, which the bake uses.
inline SliceIncident slice_incident(float theta, float phi) {
  SliceIncident s;
  s.cos_phi = std::cos(double(phi));
  s.sin_phi = std::sin(double(phi));
  constexpr double kQuarterTurnSnap = 1e-7;  // float's spacing near π/2 is 1.2e-7
  if (std::fabs(s.cos_phi) < kQuarterTurnSnap) s.cos_phi = 0, s.sin_phi = s.sin_phi > 0 ? 1 : -1;
  if (std::fabs(s.sin_phi) < kQuarterTurnSnap) s.sin_phi = 0, s.cos_phi = s.cos_phi > 0 ? 1 : -1;
  const double st = std::sin(double(theta));
  s.wo = {st * s.cos_phi, st * s.sin_phi, std::cos(double(theta))};
  return s;
}

}  // namespace brdfbake::fb
