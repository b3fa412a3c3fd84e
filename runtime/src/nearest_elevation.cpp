#include "nearest_elevation.h"

#include <algorithm>
#include <cmath>

#include "brdfbake/vec.h"

namespace brdfbake::detail {

void NearestElevation::build(int slices) {
  slices_ = std::max(slices, 1);
  const double step = (kPi / 2) / slices_;
  midpoint_sin2_.clear();
  for (int j = 0; (j - 0.5) * step <= kPi / 4; ++j) midpoint_sin2_.push_back(std::pow(std::sin((j + 0.5) * step), 2));
  first_.assign(kBuckets, 0);
  for (std::size_t b = 0; b < kBuckets; ++b) {
    const double lo = double(b) / (2.0 * kBuckets);
    first_[b] = static_cast<std::uint16_t>(std::lower_bound(midpoint_sin2_.begin(), midpoint_sin2_.end(), lo) - midpoint_sin2_.begin());
  }
}

}  // namespace brdfbake::detail
