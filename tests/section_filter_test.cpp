// The reversible filter of compressed sections (schema/include/brdfbake/section_filter.h).
#include <gtest/gtest.h>

#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/random.h"
#include "brdfbake/section_filter.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// A baked material's section (the runtime hands it back restored): filtering it turns every
// link the compiler wrote into its residual — zero below the leaf bit, except a half's two
// mirror links — and every leaf rectangle into its residual from the leaf's square, zero; the
// bounds become differences from their prediction from the slices below, mostly small.
// Restoring gives the section back byte for byte. An anisotropic material (slices below at
// phi_slices back) and an isotropic one.
TEST(SectionFilter, ACompiledTreeFiltersToZeroResidualsAndRestoresExactly) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[4].json, analytic_catalogue()[3].json}, R"({"slices": 6})")));
  auto plane_word = [](const std::uint8_t* p, std::size_t n, std::size_t i) {  // byte j of word i at j·n + i
    return p[i] | p[n + i] << 8 | p[2 * n + i] << 16 | std::uint32_t(p[3 * n + i]) << 24;
  };
  for (std::size_t k = 0; k < lib->size(); ++k) {
    const Material& m = lib->material(k);
    const std::vector<std::uint8_t> original(m.section_data(), m.section_data() + m.section_size());
    std::vector<std::uint8_t> bytes = original;
    auto* d = flatbuffers::GetMutableRoot<fb::MaterialData>(bytes.data());
    std::vector<std::uint32_t> raw_bounds;
    for (const fb::Slice* s : *d->slices())
      for (const fb::Leaf* l : *s->leaves()) raw_bounds.push_back(flatbuffers::ReadScalar<std::uint32_t>(reinterpret_cast<const std::uint8_t*>(l) + 8));
    fb::filter_section(d, true);
    ASSERT_NE(bytes, original);
    std::size_t leaf = 0, small_bounds = 0, with_prediction = 0;
    for (const fb::Slice* s : *d->slices()) {
      const auto* links = reinterpret_cast<const std::uint8_t*>(s->nodes()->Data());
      const std::size_t n = s->nodes()->size();
      std::size_t nonzero = 0;
      for (std::size_t i = 0; i < n; ++i) nonzero += (plane_word(links, n, i) & 0x7fffffffu) != 0;
      EXPECT_EQ(nonzero, s->half() == fb::SliceHalf::whole ? 0u : 2u) << m.name() << " θ " << s->theta();
      const auto* leaves = reinterpret_cast<const std::uint8_t*>(s->leaves()->Data());
      const std::size_t l = s->leaves()->size();
      std::size_t rect_nonzero = 0;
      for (std::size_t i = 0; i < 8 * l; ++i) rect_nonzero += leaves[i] != 0;  // the rectangles, packed
      EXPECT_EQ(rect_nonzero, 0u) << m.name() << " θ " << s->theta();
      for (std::size_t i = 0; i < l; ++i, ++leaf) {  // bound planes, most significant first
        const std::uint8_t* b = leaves + 8 * l;
        const std::uint32_t residual = std::uint32_t(b[i]) << 24 | b[l + i] << 16 | b[2 * l + i] << 8 | b[3 * l + i];
        EXPECT_EQ(residual & 0xffffu, raw_bounds[leaf] & 0xffffu);  // the low half passes as it is
        const bool predicted = s->theta() > d->slices()->Get(0)->theta() && raw_bounds[leaf] != 0;
        with_prediction += predicted;
        small_bounds += predicted && residual >> 16 <= 32;
      }
    }
    // Above the first elevation, many bounds are within 16 steps of 8 significant bits (13 %)
    // of their prediction, even with slices 15° apart: 19 % (anisotropic) and 34 % here since
    // sibling leaves merge back (57 % and 73 % before: a merged bound is its children's
    // largest, where the slice below may keep them apart); with no prediction, none would be.
    EXPECT_GT(small_bounds, with_prediction / 8) << m.name();
    fb::filter_section(d, false);
    EXPECT_EQ(bytes, original) << m.name();
  }
  EXPECT_TRUE(lib->material(0).phi_slices() > 1 || lib->material(1).phi_slices() > 1);
}

// Any bytes in the arrays (a damaged file) round-trip both ways: the filter is a bijection, so
// decoding cannot lose or invent information for the checks after it to miss. Random leaves
// under the compiled links (every leaf reached, rectangles and bounds predicted), under links
// partly damaged (leaves named twice, subtrees cut off, links backwards), and random links.
TEST(SectionFilter, ArbitraryArraysRoundTripBothWays) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[3].json}, R"({"slices": 4})")));
  const Material& m = lib->material(0);
  detail::Pcg32 rng(77);
  for (int round = 0; round < 30; ++round) {
    std::vector<std::uint8_t> bytes(m.section_data(), m.section_data() + m.section_size());
    auto* d = flatbuffers::GetMutableRoot<fb::MaterialData>(bytes.data());
    const int links_kind = round % 3;  // 0 compiled, 1 partly damaged, 2 random
    for (flatbuffers::uoffset_t k = 0; k < d->slices()->size(); ++k) {
      fb::Slice* s = d->mutable_slices()->GetMutableObject(k);
      auto* nodes = reinterpret_cast<std::uint8_t*>(s->mutable_nodes()->Data());
      const std::size_t n = s->nodes()->size();
      for (std::size_t i = 0; i < n; ++i) {
        if (links_kind == 2) flatbuffers::WriteScalar<std::uint32_t>(nodes + 4 * i, rng.next_u32());
        if (links_kind == 1 && rng.next_u32() % 8 == 0)  // a leaf or child link in range, or anything
          flatbuffers::WriteScalar<std::uint32_t>(nodes + 4 * i, rng.next_u32() % 3 == 0 ? rng.next_u32()
                                                                  : (rng.next_u32() & fb::kLeafLinkBit) | rng.next_u32() % n);
      }
      auto* leaves = reinterpret_cast<std::uint8_t*>(s->mutable_leaves()->Data());
      for (std::size_t i = 0; i < s->leaves()->size() * sizeof(fb::Leaf); ++i) leaves[i] = std::uint8_t(rng.next_u32());
    }
    const std::vector<std::uint8_t> random = bytes;
    fb::filter_section(d, true);
    ASSERT_NE(bytes, random) << round;
    fb::filter_section(d, false);
    ASSERT_EQ(bytes, random) << "filter then restore, round " << round;
    fb::filter_section(d, false);
    fb::filter_section(d, true);
    ASSERT_EQ(bytes, random) << "restore then filter, round " << round;
  }
}

}  // namespace
}  // namespace brdfbake::test
