// The nearest of N baked elevations θ_k = k·(π/2)/N to a direction's θ, for SliceChoice::nearest,
// without the square root and division an angle costs: it only counts the midpoints
// (j + ½)·(π/2)/N below θ. For θ ≤ 45° it compares u = x² + y² (sin²θ) with sin² of the
// midpoints, for θ > 45° u = z² (cos²θ, i.e. sin² of 90° − θ) with the same table; a bucket table
// over u ∈ [0, ½] starts the count next to the answer. (The rotation onto wo's azimuth still
// needs |(x, y)|, but nothing waits on it before the trial's leaf is picked.)
#pragma once

#include <cstdint>
#include <vector>

namespace brdfbake::detail {

class NearestElevation {
 public:
  void build(int slices);
  // Index of the nearest elevation for direction (x, y, z), z ≥ 0 (any length near 1).
  int operator()(double x, double y, double z) const {
    const double s = x * x + y * y, c = z * z, u = s <= c ? s : c;
    const auto bucket = static_cast<std::size_t>(u * (2.0 * kBuckets));
    int j = first_[bucket < kBuckets ? bucket : kBuckets - 1];
    while (j < static_cast<int>(midpoint_sin2_.size()) && u > midpoint_sin2_[j]) ++j;
    const int k = s <= c ? j : slices_ - j;  // θ_k = (N − j)·Δ = 90° − j·Δ
    return k < 0 ? 0 : k > slices_ - 1 ? slices_ - 1 : k;
  }

 private:
  static constexpr std::size_t kBuckets = 2048;
  int slices_ = 1;
  std::vector<double> midpoint_sin2_;  // sin²((j + ½)Δ) for the midpoints up to 45° + Δ
  std::vector<std::uint16_t> first_;   // per bucket of u: how many midpoints lie below it
};

}  // namespace brdfbake::detail
