#include <gtest/gtest.h>

#include <vector>

#include "leaf_columns.h"

namespace brdfbake::detail {
namespace {

fb::Leaf leaf(std::uint16_t k, float bound) { return fb::Leaf(k, std::uint16_t(k + 1), 7, 9, bound); }

bool same(const fb::Leaf& a, const fb::Leaf& b) {
  return a.x0() == b.x0() && a.y0() == b.y0() && a.width() == b.width() && a.height() == b.height() && a.bound() == b.bound();
}

// Each column returns its own leaf or its alias's, with the table's probability and the
// reciprocal that rescales the own side's remainder (0 where that side is never taken).
TEST(LeafColumns, HoldTheirAliasSlotsLeavesInline) {
  const std::vector<double> w = {0.0, 1.0, 5.0, 0.25, 3.0, 0.0, 10.0, 2.0};
  const auto n = static_cast<std::uint32_t>(w.size());
  std::vector<AliasSlot> table(n);
  AliasTableBuilder().build(w.data(), n, table.data());
  std::vector<fb::Leaf> leaves;
  for (std::uint16_t k = 0; k < n; ++k) leaves.push_back(leaf(std::uint16_t(100 * k), float(w[k])));
  std::vector<LeafColumn> columns(n);
  build_leaf_columns(table.data(), leaves.data(), n, columns.data());
  int split = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double q = columns[i].probability;
    EXPECT_EQ(q, table[i].probability) << i;
    EXPECT_TRUE(same(columns[i].own, leaves[i])) << i;
    EXPECT_TRUE(same(columns[i].other, leaves[table[i].alias])) << i;
    if (q > 0) EXPECT_NEAR(columns[i].inv_probability * q, 1.0, 1e-7) << i;
    else EXPECT_EQ(columns[i].inv_probability, 0.0f) << i;
    split += q > 0 && q < 1;
  }
  EXPECT_GE(split, 3);  // the case exercises both sides
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(columns.data()) % 32, 0u);  // one column never straddles a cache line
}

}  // namespace
}  // namespace brdfbake::detail
