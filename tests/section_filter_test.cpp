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
// mirror links — and restoring gives the section back byte for byte.
TEST(SectionFilter, ACompiledTreeFiltersToZeroResidualsAndRestoresExactly) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[3].json, analytic_catalogue()[0].json}, R"({"slices": 6})")));
  for (std::size_t k = 0; k < lib->size(); ++k) {
    const Material& m = lib->material(k);
    const std::vector<std::uint8_t> original(m.section_data(), m.section_data() + m.section_size());
    std::vector<std::uint8_t> bytes = original;
    auto* d = flatbuffers::GetMutableRoot<fb::MaterialData>(bytes.data());
    fb::filter_quadtrees(d, true);
    ASSERT_NE(bytes, original);
    for (const fb::Slice* s : *d->slices()) {
      const auto* links = reinterpret_cast<const std::uint8_t*>(s->nodes()->Data());
      const std::size_t n = s->nodes()->size();
      std::size_t nonzero = 0;
      for (std::size_t i = 0; i < n; ++i) {  // planes: byte j of link i at j·n + i
        const std::uint32_t residual = links[i] | links[n + i] << 8 | links[2 * n + i] << 16 | std::uint32_t(links[3 * n + i] & 0x7f) << 24;
        nonzero += residual != 0;
      }
      EXPECT_EQ(nonzero, s->half() == fb::SliceHalf::whole ? 0u : 2u) << m.name() << " θ " << s->theta();
    }
    fb::filter_quadtrees(d, false);
    EXPECT_EQ(bytes, original) << m.name();
  }
}

// Any bytes in the arrays (a damaged file) round-trip both ways: the filter is a bijection, so
// decoding cannot lose or invent information for the checks after it to miss.
TEST(SectionFilter, ArbitraryArraysRoundTripBothWays) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({analytic_catalogue()[3].json}, R"({"slices": 4})")));
  const Material& m = lib->material(0);
  detail::Pcg32 rng(77);
  for (int round = 0; round < 20; ++round) {
    std::vector<std::uint8_t> bytes(m.section_data(), m.section_data() + m.section_size());
    auto* d = flatbuffers::GetMutableRoot<fb::MaterialData>(bytes.data());
    for (flatbuffers::uoffset_t k = 0; k < d->slices()->size(); ++k) {
      fb::Slice* s = d->mutable_slices()->GetMutableObject(k);
      auto* nodes = reinterpret_cast<std::uint8_t*>(s->mutable_nodes()->Data());
      for (std::size_t i = 0; i < s->nodes()->size() * sizeof(fb::Node); ++i) nodes[i] = std::uint8_t(rng.next_u32());
      auto* leaves = reinterpret_cast<std::uint8_t*>(s->mutable_leaves()->Data());
      for (std::size_t i = 0; i < s->leaves()->size() * sizeof(fb::Leaf); ++i) leaves[i] = std::uint8_t(rng.next_u32());
    }
    const std::vector<std::uint8_t> random = bytes;
    fb::filter_quadtrees(d, true);
    fb::filter_quadtrees(d, false);
    ASSERT_EQ(bytes, random) << "filter then restore, round " << round;
    fb::filter_quadtrees(d, false);
    fb::filter_quadtrees(d, true);
    ASSERT_EQ(bytes, random) << "restore then filter, round " << round;
  }
}

}  // namespace
}  // namespace brdfbake::test
