// Walker's alias table, built with Vose's stable method: O(1) sampling of a discrete
// distribution from one uniform number (see runtime/src/slice_sampler.h for the lookup).
#pragma once

#include <cstdint>
#include <vector>

namespace brdfbake::compiler {

struct AliasEntry {
  double probability;   // keep the own index when the scaled remainder is below this
  std::uint32_t alias;  // the index to take otherwise
};

// Table for weights w (>= 0, not all required non-zero; all zero gives a table that never
// matters because the caller skips that slice). Deterministic: same weights, same table.
std::vector<AliasEntry> build_alias_table(const std::vector<double>& weights);

}  // namespace brdfbake::compiler
