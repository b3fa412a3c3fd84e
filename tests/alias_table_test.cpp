#include <gtest/gtest.h>

#include "alias_table.h"

namespace brdfbake::compiler {
namespace {

// The probability each index receives (own column share plus what others alias to it) is its
// normalised weight.
TEST(AliasTable, EveryIndexGetsItsShare) {
  const std::vector<double> w = {0.0, 1.0, 5.0, 0.25, 3.0, 0.0, 10.0};
  const auto table = build_alias_table(w);
  double total = 0;
  for (double x : w) total += x;
  std::vector<double> p(w.size(), 0.0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    p[i] += table[i].probability / w.size();
    p[table[i].alias] += (1 - table[i].probability) / w.size();
  }
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(p[i], w[i] / total, 1e-12) << i;
}

}  // namespace
}  // namespace brdfbake::compiler
