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
};
// 8 bytes a slot: an anisotropic material's tables are megabytes, read at random. The pick
// rescales the remainder to a fresh uniform by a division; the reciprocals that slots once kept
// for a product made them 16 bytes, and dropping them took a brushed Ward–Dür sample from
// 5.1–5.5 to 4.3–4.9× the cost of a cosine sample with f (blue Ward 3.0 → 2.9×; 3 interleaved
// benchmark runs each).
static_assert(sizeof(AliasSlot) == 8, "a slot is a float and an index");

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
