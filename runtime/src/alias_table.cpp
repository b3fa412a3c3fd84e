#include "alias_table.h"

#include <algorithm>
#include <cmath>

namespace brdfbake::detail {

void quantize_weights(const double* weights, std::uint32_t n, std::uint64_t* parts) {
  const std::uint64_t whole = std::uint64_t(n) * kSlotParts;
  double total = 0;
  for (std::uint32_t i = 0; i < n; ++i) total += weights[i];
  if (!(total > 0)) {
    for (std::uint32_t i = 0; i < n; ++i) parts[i] = kSlotParts;
    return;
  }
  // ceil(w · scale) with scale a part per index short of n · kSlotParts / Σw: the ceilings
  // overshoot w · scale by less than one part each, so they fit in the whole but for the
  // product's rounding, which the largest weight's parts absorb either way.
  const double scale = double(n) * (kSlotParts - 1) / total;
  std::uint64_t sum = 0;
  std::uint32_t largest = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double x = std::ceil(weights[i] * scale);
    parts[i] = weights[i] > 0 ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(x)) : 0;
    sum += parts[i];
    if (weights[i] > weights[largest]) largest = i;
  }
  parts[largest] += whole - sum;  // unsigned: a (never seen) overshoot is taken back from it
}

void AliasTableBuilder::build(const std::uint64_t* parts, std::uint32_t n, AliasSlot* table) {
  // Parts still to place per index; indices below a column borrow the rest of theirs from one
  // above (Vose 1991). Integers, so every column is placed exactly and what remains at the end
  // is whole columns. Worklists in index order keep the result deterministic.
  std::vector<std::uint64_t>& left = left_;
  std::vector<std::uint32_t>&small = small_, &large = large_;
  left.assign(parts, parts + n);
  small.clear();
  large.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    table[i] = {0, static_cast<std::uint16_t>(i)};
    (left[i] < kSlotParts ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back(), l = large.back();
    small.pop_back();
    table[s] = {static_cast<std::uint16_t>(left[s]), static_cast<std::uint16_t>(l)};
    left[l] -= kSlotParts - left[s];
    if (left[l] < kSlotParts) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Whatever remains keeps its whole column (alias = itself, so `keep` does not matter).
}

}  // namespace brdfbake::detail
