// Walker's alias table, built with Vose's stable method: O(1) sampling of a discrete
// distribution from one uniform number (runtime/src/slice_sampler.h looks it up). The runtime
// builds one per slice when a material is opened, from the leaves' stored volumes, so the
// table and the envelope the pdf assumes are the same numbers by construction.
#pragma once

#include <cstdint>
#include <vector>

namespace brdfbake::detail {

struct AliasSlot {
  float probability;    // keep the own index when the scaled remainder is below this
  std::uint32_t alias;  // the index to take otherwise
  // 1/probability and 1/(1 − probability) (0 where that side is never taken): the pick
  // rescales the remainder to a fresh uniform by a product, not a division. Floats keep the
  // slot at 16 bytes (an anisotropic material's tables are megabytes, read at random); the
  // rounding (< 1e-7 relative) stretches the fresh uniform by at most that before its clamp
  // below 1: far below the float rounding of the sampled direction itself.
  float inv_own, inv_alias;
};

// Builds tables one after another, reusing its scratch lists.
class AliasTableBuilder {
 public:
  // Fills table[0, n) for weights[0, n) (>= 0; all zero gives a table that never matters,
  // because a slice without energy is never sampled). Same weights, same table.
  void build(const double* weights, std::uint32_t n, AliasSlot* table);

 private:
  std::vector<double> scaled_;
  std::vector<std::uint32_t> small_, large_;
};

}  // namespace brdfbake::detail
