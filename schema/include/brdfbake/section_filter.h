// The reversible filter a compressed section passes through before zstd
// (fb::Compression::zstd): the compiler applies it to every slice's nodes and leaves, the
// runtime undoes it after inflating, so the MaterialData it verifies and samples from is the
// one the compiler built, byte for byte. (A measured table has its own section and planes:
// table_planes.h.)
//
// What zstd gains, in three steps:
// - Leaves from the tree: walking the links gives every leaf its square, and a leaf's
//   rectangle is a function of its square (fb::disk_rect), so it becomes a residual that is
//   zero for every leaf the compiler writes. Its bound becomes the difference from the bound
//   extrapolated from the slices one and two elevations below (same azimuth) at the square's
//   corner, zigzagged in its high half (the low half of a stored bound is zero): neighbouring
//   elevations' trees are alike, and their bounds change smoothly.
// - Links from breadth-first order: the k-th split node's children start at 1 + 4k, the j-th
//   leaf node names leaf j, so links become residuals from that prediction, zero for every
//   tree the compiler writes but a half's two mirror links.
// - Byte planes: links as 4 planes; leaves as their 8 rectangle bytes, then the bounds as 4
//   planes, most significant first.
// Together they take the brushed Ward–Dür example to about half its unfiltered size after zstd
// (docs/performance.md).
// Every step is a bijection on any bytes (residuals modulo 2^16, 2^32 or 2^31 under the kept
// leaf bit, a zigzag, permutations; a leaf's square comes from the links alone, both directions
// read the slice below decoded, and the restore undoes the leaves' steps in the reverse order),
// so a damaged section decodes to some buffer the runtime's checks then judge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/table_planes.h"

namespace brdfbake::fb {
namespace filter_detail {

constexpr std::uint32_t kLeaf = kLeafLinkBit, kLow = ~kLeafLinkBit, kMirror = kMirrorLink;  // slice_half.h

inline std::uint32_t load32(const std::uint8_t* p) { return flatbuffers::ReadScalar<std::uint32_t>(p); }
inline void store32(std::uint8_t* p, std::uint32_t v) { flatbuffers::WriteScalar<std::uint32_t>(p, v); }
inline std::uint16_t load16(const std::uint8_t* p) { return flatbuffers::ReadScalar<std::uint16_t>(p); }
inline void store16(std::uint8_t* p, std::uint16_t v) { flatbuffers::WriteScalar<std::uint16_t>(p, v); }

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
  if (split) return split_planes(from, n, size, p);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < size; ++j) p[i * size + j] = from[j * n + i];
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

// A node's square (depth and position on that depth's grid; depth −1 where the walk from the
// root never reached the node) and its partners in the two slices below: the node there over
// the same square, or the leaf that holds it (kNoPartner: no such slice).
struct Square {
  std::int8_t depth = -1;
  std::uint16_t ix = 0, iy = 0;
  std::uint32_t partner[2] = {0, 0};
};
constexpr int kGridDepth = 16;  // squares of one leaf-grid step
constexpr std::uint32_t kNoPartner = 0xffffffffu;

// The children of split node i of tree `a`, if its link is one the walks follow: forward (after
// the node) and the four in range. A damaged tree is walked in one pass, without revisiting.
inline bool children_of(const Arrays& a, std::size_t i, std::uint32_t* first) {
  const std::uint32_t link = load32(a.nodes + 4 * i);
  *first = link;
  return !(link & kLeaf) && link > i && link + std::uint64_t(4) <= a.node_count;
}

// Squares and partners of every node reached from the root, each node taking the first square
// it is given. A partner that is a leaf (or a link not followed) stays the partner of the
// children: its leaf holds their squares too.
inline void node_squares(const Arrays& a, const Arrays* const below[2], std::vector<Square>* out) {
  out->assign(a.node_count, Square{});
  if (a.node_count == 0) return;
  (*out)[0].depth = 0;
  for (int b = 0; b < 2; ++b) (*out)[0].partner[b] = below[b] && below[b]->node_count > 0 ? 0 : kNoPartner;
  for (std::size_t i = 0; i < a.node_count; ++i) {
    const Square s = (*out)[i];
    std::uint32_t first;
    if (s.depth < 0 || s.depth >= kGridDepth || !children_of(a, i, &first)) continue;
    std::uint32_t below_first[2] = {0, 0};
    bool splits[2];
    for (int b = 0; b < 2; ++b) splits[b] = s.partner[b] != kNoPartner && children_of(*below[b], s.partner[b], &below_first[b]);
    for (std::uint32_t c = 0; c < 4; ++c) {
      Square& child = (*out)[first + c];
      if (child.depth >= 0) continue;
      child = {std::int8_t(s.depth + 1), std::uint16_t(2 * s.ix + (c & 1)), std::uint16_t(2 * s.iy + (c >> 1)),
               {splits[0] ? below_first[0] + c : s.partner[0], splits[1] ? below_first[1] + c : s.partner[1]}};
    }
  }
}

// The bound bits a slice below has at the lower-left corner of a square whose partner is
// `node`: the leaf holding it, down the first children where that slice splits further; 0
// where no leaf is reached (no slice below, a mirror link, a damaged link).
inline std::uint32_t bound_bits_below(const Arrays* below, std::uint32_t node) {
  if (node == kNoPartner) return 0;
  for (int depth = 0; depth <= kGridDepth; ++depth) {
    const std::uint32_t link = load32(below->nodes + 4 * node);
    if (link == kMirror) return 0;
    if (link & kLeaf) return (link & kLow) < below->leaf_count ? load32(below->leaves + sizeof(Leaf) * (link & kLow) + 8) : 0;
    if (!children_of(*below, node, &node)) return 0;
  }
  return 0;
}

// A bound's difference from its prediction with the high half zigzagged (small differences of
// either sign become small numbers), and back.
inline std::uint32_t zigzag_high(std::uint32_t d) {
  const auto h = static_cast<std::uint16_t>(d >> 16);
  const auto z = static_cast<std::uint16_t>((h << 1) ^ -(h >> 15));
  return std::uint32_t(z) << 16 | (d & 0xffffu);
}
inline std::uint32_t unzigzag_high(std::uint32_t v) {
  const auto z = static_cast<std::uint16_t>(v >> 16);
  const auto h = static_cast<std::uint16_t>((z >> 1) ^ -(z & 1));
  return std::uint32_t(h) << 16 | (v & 0xffffu);
}

// A bound predicted from the bounds one and two elevations below at the same point, b1 and b2
// (0: none): a positive float's bits grow like its logarithm, so 2 b1 − b2 carries on the
// change of log M from one elevation to the next (b1 alone where there is no b2).
inline std::uint32_t extrapolated(std::uint32_t b1, std::uint32_t b2) { return b1 != 0 && b2 != 0 ? 2 * b1 - b2 : b1; }

// The tree step on the natural layout of the arrays: each leaf a node reaches gets its
// rectangle less fb::disk_rect of the node's square and its bound as the zigzagged difference
// from the bound extrapolated from the two slices `below` (one and two elevations down) at the
// square's corner. A damaged tree may name a leaf twice; the restore then undoes the steps in
// the reverse order.
inline void leaves_from_tree(const Arrays& a, const Arrays* const below[2], bool forward, std::vector<Square>* squares) {
  node_squares(a, below, squares);
  for (std::size_t k = 0; k < a.node_count; ++k) {
    const std::size_t i = forward ? k : a.node_count - 1 - k;
    const Square s = (*squares)[i];
    const std::uint32_t link = load32(a.nodes + 4 * i);
    if (s.depth < 0 || !(link & kLeaf) || link == kMirror || (link & kLow) >= a.leaf_count) continue;
    std::uint8_t* leaf = a.leaves + sizeof(Leaf) * (link & kLow);
    std::uint16_t rect[4];
    disk_rect(s.depth, s.ix, s.iy, &rect[0], &rect[1], &rect[2], &rect[3]);
    for (int j = 0; j < 4; ++j) store16(leaf + 2 * j, std::uint16_t(forward ? load16(leaf + 2 * j) - rect[j] : load16(leaf + 2 * j) + rect[j]));
    const std::uint32_t predicted =
        extrapolated(bound_bits_below(below[0], s.partner[0]), bound_bits_below(below[1], s.partner[1]));
    const std::uint32_t bits = load32(leaf + 8);
    store32(leaf + 8, forward ? zigzag_high(bits - predicted) : unzigzag_high(bits) + predicted);
  }
}

// One slice's arrays; `below` are the slices one and two elevations down in their natural
// layout (the filter runs down the slices, the restore up).
inline void arrays(const Arrays& a, const Arrays* const below[2], bool forward, std::vector<std::uint8_t>* scratch,
                   std::vector<Square>* squares) {
  if (forward) {
    if (a.nodes && a.leaves) leaves_from_tree(a, below, true, squares);
    if (a.nodes) links(a.nodes, a.node_count, false), planes(a.nodes, a.node_count, 4, true, scratch);
    if (a.leaves) leaves(a.leaves, a.leaf_count, true, scratch);
  } else {
    if (a.nodes) planes(a.nodes, a.node_count, 4, false, scratch), links(a.nodes, a.node_count, true);
    if (a.leaves) leaves(a.leaves, a.leaf_count, false, scratch);
    if (a.nodes && a.leaves) leaves_from_tree(a, below, false, squares);
  }
}

}  // namespace filter_detail

// Filters (forward) or restores (!forward) every slice's arrays of a MaterialData in place.
// Restoring needs a buffer the FlatBuffers verifier has passed, and the verifier again after:
// a damaged file's arrays may overlap each other or the sizes and offsets around them, so every
// array's span is read before any is written (writes stay inside the buffer), and what the
// writes did to the structure is for the second verification to judge.
inline void filter_section(MaterialData* d, bool forward) {
  std::vector<filter_detail::Arrays> spans;
  if (auto* slices = d->mutable_slices())
    for (flatbuffers::uoffset_t i = 0; i < slices->size(); ++i) {
      Slice* s = slices->GetMutableObject(i);
      filter_detail::Arrays a;
      if (auto* n = s ? s->mutable_nodes() : nullptr) a.nodes = reinterpret_cast<std::uint8_t*>(n->Data()), a.node_count = n->size();
      if (auto* l = s ? s->mutable_leaves() : nullptr) a.leaves = reinterpret_cast<std::uint8_t*>(l->Data()), a.leaf_count = l->size();
      spans.push_back(a);
    }
  // Slices are elevation-major (index θ · phi_slices + φ): the one below is phi_slices back.
  const std::size_t step = d->settings() && d->settings()->phi_slices() > 0 ? std::size_t(d->settings()->phi_slices()) : 0;
  std::vector<std::uint8_t> scratch;
  std::vector<filter_detail::Square> squares;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    const std::size_t i = forward ? spans.size() - 1 - k : k;
    const filter_detail::Arrays* below[2];
    for (std::size_t b = 0; b < 2; ++b) {
      const std::size_t back = (b + 1) * step;
      below[b] = step > 0 && i >= back && spans[i - back].nodes && spans[i - back].leaves ? &spans[i - back] : nullptr;
    }
    filter_detail::arrays(spans[i], below, forward, &scratch, &squares);
  }
}

}  // namespace brdfbake::fb
