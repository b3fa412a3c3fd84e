// Walker's alias table, built with Vose's stable method in integers: O(1) sampling of a
// discrete distribution from one uniform number (runtime/src/slice_sampler.h looks it up). The
// runtime builds one per slice when a material is opened, from the leaves' stored volumes.
//
// A slot is 4 bytes: an anisotropic material's tables are megabytes read at random, and at 8
// bytes a slot (a float share, a 32-bit index) they and the leaves overflowed a 1 MB L2 by
// more. The shares are whole 1/65536ths of a column, so the table gives each index exactly the
// integer parts it was built from; quantize_weights() makes those parts never fall short of
// the weights by more than 1/65535 relative, and the slice turns that difference into its
// leaves' bounds (library.cpp), which keeps the samples exactly ∝ g.
#pragma once

#include <cstdint>
#include <vector>

namespace brdfbake::detail {

constexpr std::uint32_t kSlotParts = 65536;     // one slot's column
constexpr std::uint32_t kMaxAliasIndices = 65536;  // an index fits 16 bits

struct AliasSlot {
  std::uint16_t keep;   // parts of the column (of 65536) its own index keeps
  std::uint16_t alias;  // the index the rest goes to; its own index where it keeps them all
};
static_assert(sizeof(AliasSlot) == 4, "a slot is two 16-bit numbers");

// Integer parts for weights[0, n) (≥ 0, n ≤ kMaxAliasIndices): they sum to n · kSlotParts, are
// zero exactly where the weights are, and parts[i] ≥ weights[i] · n (kSlotParts − 1) / Σ weights
// (the largest weight takes what rounding leaves over). All weights zero: every part is a
// column, a table that never matters because a slice without energy is never sampled.
void quantize_weights(const double* weights, std::uint32_t n, std::uint64_t* parts);

// Builds tables one after another, reusing its scratch lists.
class AliasTableBuilder {
 public:
  // Fills table[0, n) for integer parts[0, n) summing to n · kSlotParts: index i is then
  // picked with probability exactly parts[i] / (n · kSlotParts). Same parts, same table.
  void build(const std::uint64_t* parts, std::uint32_t n, AliasSlot* table);

 private:
  std::vector<std::uint64_t> left_;
  std::vector<std::uint32_t> small_, large_;
};

}  // namespace brdfbake::detail
