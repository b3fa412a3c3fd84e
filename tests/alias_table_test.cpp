#include <gtest/gtest.h>

#include "alias_table.h"

namespace brdfbake::detail {
namespace {

// The probability each index receives (own column share plus what others alias to it) is its
// normalised weight.
TEST(AliasTable, EveryIndexGetsItsShare) {
  const std::vector<double> w = {0.0, 1.0, 5.0, 0.25, 3.0, 0.0, 10.0};
  std::vector<AliasSlot> table(w.size());
  AliasTableBuilder().build(w.data(), static_cast<std::uint32_t>(w.size()), table.data());
  double total = 0;
  for (double x : w) total += x;
  std::vector<double> p(w.size(), 0.0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    p[i] += table[i].probability / w.size();
    p[table[i].alias] += (1 - table[i].probability) / w.size();
  }
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(p[i], w[i] / total, 1e-7) << i;  // float column shares
}

// A builder reused for a second, longer table gives the same table as a fresh one.
TEST(AliasTable, ReusedBuilderMatchesAFreshOne) {
  AliasTableBuilder reused;
  const std::vector<double> a = {3.0, 1.0}, b = {0.5, 2.0, 0.0, 7.0, 1.5};
  std::vector<AliasSlot> ta(a.size()), tb(b.size()), fresh(b.size());
  reused.build(a.data(), 2, ta.data());
  reused.build(b.data(), 5, tb.data());
  AliasTableBuilder().build(b.data(), 5, fresh.data());
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(tb[i].probability, fresh[i].probability) << i;
    EXPECT_EQ(tb[i].alias, fresh[i].alias) << i;
  }
}

}  // namespace
}  // namespace brdfbake::detail
