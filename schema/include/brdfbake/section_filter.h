// The reversible filter a compressed section's quadtrees pass through before zstd
// (fb::Compression::zstd): the compiler applies it to every slice's nodes and leaves, the
// runtime undoes it after inflating, so the MaterialData it verifies and samples from is the
// one the compiler built, byte for byte.
//
// What zstd gains: a breadth-first tree's links are predictable (the k-th split node's
// children start at 1 + 4k, the j-th leaf node names leaf j), so they become residuals from
// that prediction, zero for every tree the compiler writes; a leaf's bound is a float whose low
// half is zero and whose high bytes change slowly, so the bounds go as byte planes after the
// rectangles. Brushed Ward–Dür (450 quadtrees) 139.8 → 113.5 KB at level 6, the example library
// −18 %. Both steps are bijections on any bytes (residuals modulo 2^31 under the kept leaf bit,
// permutations), so a damaged section decodes to some buffer the runtime's checks then judge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/slice_half.h"

namespace brdfbake::fb {
namespace filter_detail {

constexpr std::uint32_t kLeaf = kLeafLinkBit, kLow = ~kLeafLinkBit, kMirror = kMirrorLink;  // slice_half.h

inline std::uint32_t load32(const std::uint8_t* p) { return flatbuffers::ReadScalar<std::uint32_t>(p); }
inline void store32(std::uint8_t* p, std::uint32_t v) { flatbuffers::WriteScalar<std::uint32_t>(p, v); }

// Link i ↔ its residual; `decode` tells the direction. The prediction advances on the decoded
// link, which both directions know when they need it.
inline void links(std::uint8_t* p, std::size_t n, bool decode) {
  std::uint32_t next_leaf = 0, next_child = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t in = load32(p + 4 * i);
    const std::uint32_t predicted = in & kLeaf ? next_leaf : next_child;
    const std::uint32_t low = decode ? in + predicted : in - predicted;
    const std::uint32_t link = decode ? (in & kLeaf) | (low & kLow) : in;
    store32(p + 4 * i, (in & kLeaf) | (low & kLow));
    if (!(link & kLeaf)) next_child += 4;
    else if (link != kMirror) ++next_leaf;
  }
}

// Records of `size` bytes → byte planes, byte j of every record together (`split`), or back.
inline void planes(std::uint8_t* p, std::size_t n, std::size_t size, bool split, std::vector<std::uint8_t>* scratch) {
  scratch->assign(p, p + n * size);
  const std::uint8_t* from = scratch->data();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < size; ++j) {
      if (split) p[j * n + i] = from[i * size + j];
      else p[i * size + j] = from[j * n + i];
    }
}

// Leaves: the rectangles (8 bytes a leaf) stay records, packed in front; the bounds' 4 bytes
// follow as planes, most significant first.
inline void leaves(std::uint8_t* p, std::size_t n, bool split, std::vector<std::uint8_t>* scratch) {
  static_assert(sizeof(Leaf) == 12, "a leaf is a rectangle of four uint16 and a float bound");
  scratch->assign(p, p + n * sizeof(Leaf));
  const std::uint8_t* from = scratch->data();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* record = p + i * sizeof(Leaf);
    std::uint8_t* packed = p + i * 8;
    if (split) std::memcpy(packed, from + i * sizeof(Leaf), 8);
    else std::memcpy(record, from + i * 8, 8);
    for (std::size_t j = 0; j < 4; ++j) {  // little-endian float: byte 3 is the sign and exponent
      std::uint8_t* plane = p + n * 8 + (3 - j) * n + i;
      if (split) *plane = from[i * sizeof(Leaf) + 8 + j];
      else record[8 + j] = from[n * 8 + (3 - j) * n + i];
    }
  }
}

struct Arrays {
  std::uint8_t *nodes = nullptr, *leaves = nullptr;
  std::size_t node_count = 0, leaf_count = 0;
};

inline void arrays(const Arrays& a, bool forward, std::vector<std::uint8_t>* scratch) {
  if (a.nodes && forward) links(a.nodes, a.node_count, false), planes(a.nodes, a.node_count, 4, true, scratch);
  if (a.nodes && !forward) planes(a.nodes, a.node_count, 4, false, scratch), links(a.nodes, a.node_count, true);
  if (a.leaves) leaves(a.leaves, a.leaf_count, forward, scratch);
}

}  // namespace filter_detail

// Filters (forward) or restores (!forward) every slice's arrays of a MaterialData in place.
// Restoring needs a buffer the FlatBuffers verifier has passed, and the verifier again after:
// a damaged file's arrays may overlap each other or the sizes and offsets around them, so every
// array's span is read before any is written (writes stay inside the buffer), and what the
// writes did to the structure is for the second verification to judge.
inline void filter_quadtrees(MaterialData* d, bool forward) {
  std::vector<filter_detail::Arrays> spans;
  if (auto* slices = d->mutable_slices())
    for (flatbuffers::uoffset_t i = 0; i < slices->size(); ++i) {
      Slice* s = slices->GetMutableObject(i);
      filter_detail::Arrays a;
      if (auto* n = s ? s->mutable_nodes() : nullptr) a.nodes = reinterpret_cast<std::uint8_t*>(n->Data()), a.node_count = n->size();
      if (auto* l = s ? s->mutable_leaves() : nullptr) a.leaves = reinterpret_cast<std::uint8_t*>(l->Data()), a.leaf_count = l->size();
      spans.push_back(a);
    }
  std::vector<std::uint8_t> scratch;
  for (const filter_detail::Arrays& a : spans) filter_detail::arrays(a, forward, &scratch);
}

}  // namespace brdfbake::fb
