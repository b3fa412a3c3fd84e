// The sampling hot path inside a slice (runtime/src/slice_sampler.h): which leaf a uniform
// picks, the fresh uniform it hands on from the part of u the pick did not use, and where a
// trial's point lands in a whole slice and in a half one.
#include <gtest/gtest.h>

#include <vector>

#include "brdfbake/leaf_rect.h"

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
  std::vector<std::uint64_t> parts(n);
  quantize_weights(weights.data(), n, parts.data());
  std::vector<AliasSlot> slots(n);
  AliasTableBuilder().build(parts.data(), n, slots.data());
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
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_NEAR(double(picks[i]) / kPoints, double(parts[i]) / (n * kSlotParts), 1e-6) << "leaf " << i;
    for (int b = 0; b < kBins; ++b)
      EXPECT_NEAR(bins[i][b], picks[i] / double(kBins), 0.01 * picks[i] / kBins + 1) << "leaf " << i << " bin " << b;
  }
}

// A half slice's trial point: over a regular grid of (u, v), half the points land in the leaf
// and half in its mirror image, each side's points evenly spread over it (the mirrored ones,
// mirrored back, fill the leaf's 8 × 8 cells equally too). A whole slice's point is the leaf's.
TEST(SliceSampler, AHalfSliceSpreadsItsTrialsEvenlyOverTheLeafAndItsMirror) {
  fb::Leaf leaf(8192, 16384, 4095, 2047, 1.0f);  // [−0.75, −0.625] × [−0.5, −0.4375]
  const double x0 = fb::leaf_x0(leaf), y0 = fb::leaf_y0(leaf), w = fb::leaf_width(leaf), h = fb::leaf_height(leaf);
  for (int axis = 0; axis < 3; ++axis) {  // whole, mirrored across y = 0, across x = 0
    SliceState slice;
    slice.fold_y = axis == 1 ? 1.0 : 0.0;
    slice.fold_x = axis == 2 ? 1.0 : 0.0;
    constexpr int kSide = 400, kCells = 8;
    int cells[2][kCells][kCells] = {};
    for (int i = 0; i < kSide; ++i)
      for (int j = 0; j < kSide; ++j) {
        const double u = (i + 0.5) / kSide, v = (j + 0.5) / kSide;
        double px, py;
        trial_point(slice, leaf, u, v, &px, &py);
        if (axis == 0) {
          double lx, ly;
          fb::leaf_point(leaf, u, v, &lx, &ly);
          ASSERT_EQ(px, lx);
          ASSERT_EQ(py, ly);
        }
        const int mirrored = (axis == 1 && py > 0) || (axis == 2 && px > 0);
        if (mirrored) (axis == 1 ? py : px) *= -1;
        const double fx = (px - x0) / w, fy = (py - y0) / h;
        ASSERT_TRUE(fx >= 0 && fx <= 1 && fy >= 0 && fy <= 1) << axis << ": (" << px << ", " << py << ")";
        ++cells[mirrored][std::min(int(fx * kCells), kCells - 1)][std::min(int(fy * kCells), kCells - 1)];
      }
    const int sides = axis == 0 ? 1 : 2, per_cell = kSide * kSide / (sides * kCells * kCells);
    for (int m = 0; m < sides; ++m)
      for (int a = 0; a < kCells; ++a)
        for (int b = 0; b < kCells; ++b) EXPECT_EQ(cells[m][a][b], per_cell) << "axis " << axis << " side " << m << " cell " << a << ", " << b;
  }
}

}  // namespace
}  // namespace brdfbake::detail
