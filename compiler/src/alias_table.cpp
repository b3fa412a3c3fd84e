#include "alias_table.h"

namespace brdfbake::compiler {

std::vector<AliasEntry> build_alias_table(const std::vector<double>& weights) {
  const std::size_t n = weights.size();
  std::vector<AliasEntry> table(n);
  double total = 0;
  for (double w : weights) total += w;
  for (std::size_t i = 0; i < n; ++i) table[i] = {1.0, static_cast<std::uint32_t>(i)};
  if (!(total > 0)) return table;

  // Scaled so that the mean is 1; indices below 1 borrow the rest of their column from one
  // index above 1 (Vose 1991). Worklists in index order keep the result deterministic.
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small, large;
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] = weights[i] * static_cast<double>(n) / total;
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
  }
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back(), l = large.back();
    small.pop_back();
    table[s] = {scaled[s], l};
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Whatever remains is 1 up to rounding: it keeps its own column.
  for (std::uint32_t i : small) table[i] = {1.0, i};
  for (std::uint32_t i : large) table[i] = {1.0, i};
  return table;
}

}  // namespace brdfbake::compiler
