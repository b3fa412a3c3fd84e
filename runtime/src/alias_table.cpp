#include "alias_table.h"

namespace brdfbake::detail {
namespace {

// A slot keeping its own index with probability q (else taking `alias`).
AliasSlot make_slot(float q, std::uint32_t alias) { return {q, alias}; }

}  // namespace

void AliasTableBuilder::build(const double* weights, std::uint32_t n, AliasSlot* table) {
  double total = 0;
  for (std::uint32_t i = 0; i < n; ++i) total += weights[i];
  for (std::uint32_t i = 0; i < n; ++i) table[i] = make_slot(1.0f, i);
  if (!(total > 0)) return;

  // Scaled so that the mean is 1; indices below 1 borrow the rest of their column from one
  // index above 1 (Vose 1991). Worklists in index order keep the result deterministic.
  std::vector<double>& scaled = scaled_;
  std::vector<std::uint32_t>&small = small_, &large = large_;
  scaled.resize(n);
  small.clear();
  large.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    scaled[i] = weights[i] * static_cast<double>(n) / total;
    (scaled[i] < 1.0 ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back(), l = large.back();
    small.pop_back();
    table[s] = make_slot(static_cast<float>(scaled[s]), l);
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Whatever remains is 1 up to rounding: it keeps its own column.
  for (std::uint32_t i : small) table[i] = make_slot(1.0f, i);
  for (std::uint32_t i : large) table[i] = make_slot(1.0f, i);
}

}  // namespace brdfbake::detail
