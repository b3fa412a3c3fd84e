// The alias pick of the sampling hot path (runtime/src/slice_sampler.h): which leaf a uniform
// picks, and the fresh uniform it hands on from the part of u the pick did not use.
#include <gtest/gtest.h>

#include <vector>

#include "alias_table.h"
#include "slice_sampler.h"

namespace brdfbake::detail {
namespace {

// Over a fine regular grid of u, every leaf is picked in proportion to its weight, and the
// uniforms handed on with it fill [0, 1) evenly (20 bins within 1 % of their share). Each
// slot maps its own part and its alias part of u onto [0, 1) affinely; a wrong rescaling
// (the own side's divisor on the alias side, say) piles them up at the clamp below 1.
TEST(SliceSampler, PickedLeavesGetTheirShareAndHandOnAUniform) {
  const std::vector<double> weights = {1.0, 3.0, 0.5, 2.0, 0.0, 1.5, 4.0};
  const auto n = static_cast<std::uint32_t>(weights.size());
  std::vector<fb::Leaf> leaves(n);
  std::vector<AliasSlot> slots(n);
  AliasTableBuilder().build(weights.data(), n, slots.data());
  SliceState slice;
  slice.leaves = leaves.data();
  slice.alias = slots.data();
  slice.leaf_count = n;

  constexpr int kPoints = 1400000, kBins = 20;
  std::vector<std::vector<int>> bins(n, std::vector<int>(kBins, 0));
  std::vector<int> picks(n, 0);
  for (int k = 0; k < kPoints; ++k) {
    double rest = -1;
    const fb::Leaf& leaf = pick_leaf(slice, (k + 0.5) / kPoints, &rest);
    const auto index = static_cast<std::size_t>(&leaf - leaves.data());
    ASSERT_LT(index, leaves.size());
    ASSERT_GE(rest, 0.0);
    ASSERT_LT(rest, 1.0);
    ++picks[index];
    ++bins[index][static_cast<int>(rest * kBins)];
  }
  double total = 0;
  for (double w : weights) total += w;
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_NEAR(double(picks[i]) / kPoints, weights[i] / total, 1e-6) << "leaf " << i;  // float column shares
    for (int b = 0; b < kBins; ++b)
      EXPECT_NEAR(bins[i][b], picks[i] / double(kBins), 0.01 * picks[i] / kBins + 1) << "leaf " << i << " bin " << b;
  }
}

}  // namespace
}  // namespace brdfbake::detail
