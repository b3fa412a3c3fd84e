#include "nearest_azimuth.h"

#include "brdfbake/vec.h"

namespace brdfbake::detail {

void NearestAzimuth::build(double origin, int stored) {
  cos_ = std::cos(origin);
  sin_ = std::sin(origin);
  turned_ = origin != 0;
  midpoints_.clear();
  const double step = (kPi / 2) / (stored - 1);
  for (int k = 0; k + 1 < stored; ++k) midpoints_.push_back({std::cos((k + 0.5) * step), std::sin((k + 0.5) * step)});
}

}  // namespace brdfbake::detail
