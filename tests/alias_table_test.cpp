#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "alias_table.h"
#include "brdfbake/random.h"

namespace brdfbake::detail {
namespace {

// The parts each index receives: its own column's kept parts plus what other slots alias to it.
std::vector<std::uint64_t> received(const std::vector<AliasSlot>& table) {
  std::vector<std::uint64_t> got(table.size(), 0);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const bool whole = table[i].alias == i;
    got[i] += whole ? kSlotParts : table[i].keep;
    if (!whole) got[table[i].alias] += kSlotParts - table[i].keep;
  }
  return got;
}

// Every index receives exactly its parts, for weights from zero to 1e-12 of the largest.
TEST(AliasTable, EveryIndexReceivesExactlyItsParts) {
  const std::vector<double> w = {0.0, 1.0, 5.0, 0.25, 3.0, 0.0, 10.0, 1e-12, 7.5e-6};
  const auto n = static_cast<std::uint32_t>(w.size());
  std::vector<std::uint64_t> parts(n);
  quantize_weights(w.data(), n, parts.data());
  std::vector<AliasSlot> table(n);
  AliasTableBuilder().build(parts.data(), n, table.data());
  EXPECT_EQ(received(table), parts);
}

// Parts sum to the table's columns, vanish exactly where the weights do, and never fall short
// of the weights by more than 1/65535 relative: c = max w/parts times Σ parts, the envelope a
// slice samples with, stays within that of Σ w. Random weights spanning 12 decades, 200 sets.
TEST(AliasTable, QuantizedPartsFallShortOfNoWeightByMoreThanOnePartIn65535) {
  Pcg32 rng(7);
  for (int set = 0; set < 200; ++set) {
    const auto n = static_cast<std::uint32_t>(1 + rng.next_u32() % 3000);
    std::vector<double> w(n);
    for (double& x : w) x = rng.next_double() < 0.1 ? 0.0 : std::pow(10.0, -12 * rng.next_double());
    std::vector<std::uint64_t> parts(n);
    quantize_weights(w.data(), n, parts.data());
    ASSERT_EQ(std::accumulate(parts.begin(), parts.end(), std::uint64_t(0)), std::uint64_t(n) * kSlotParts) << set;
    double c = 0, total = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      ASSERT_EQ(parts[i] == 0, w[i] == 0) << set << " " << i;
      if (parts[i] > 0) c = std::max(c, w[i] / double(parts[i]));
      total += w[i];
    }
    if (total == 0) continue;
    EXPECT_LE(c * double(n) * kSlotParts, total * (1 + 1.0 / (kSlotParts - 1)) * (1 + 1e-12)) << set;
    std::vector<AliasSlot> table(n);
    AliasTableBuilder().build(parts.data(), n, table.data());
    ASSERT_EQ(received(table), parts) << set;
  }
}

// A builder reused for a second, longer table gives the same table as a fresh one.
TEST(AliasTable, ReusedBuilderMatchesAFreshOne) {
  AliasTableBuilder reused;
  const std::vector<double> a = {3.0, 1.0}, b = {0.5, 2.0, 0.0, 7.0, 1.5};
  std::vector<std::uint64_t> pa(a.size()), pb(b.size());
  quantize_weights(a.data(), 2, pa.data());
  quantize_weights(b.data(), 5, pb.data());
  std::vector<AliasSlot> ta(a.size()), tb(b.size()), fresh(b.size());
  reused.build(pa.data(), 2, ta.data());
  reused.build(pb.data(), 5, tb.data());
  AliasTableBuilder().build(pb.data(), 5, fresh.data());
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(tb[i].keep, fresh[i].keep) << i;
    EXPECT_EQ(tb[i].alias, fresh[i].alias) << i;
  }
}

}  // namespace
}  // namespace brdfbake::detail
