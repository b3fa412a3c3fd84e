// Bounds never undercut g, and the mean trials stay below n_max where the depth allows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/random.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

class Bounds : public ::testing::TestWithParam<CatalogueEntry> {};

TEST_P(Bounds, NoProbeExceedsItsLeafBoundAndTrialsStayUnderNMax) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({c.json}, R"({"slices": 30})")));
  const Material& m = lib->material(0);
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  const auto map = static_cast<DiskMap>(data->settings()->disk_map());
  const double n_max = data->settings()->n_max();
  const int max_depth = data->settings()->max_depth();
  detail::Pcg32 rng(2024);
  std::uint64_t probes = 0;
  for (const fb::Slice* s : *data->slices()) {
    const double st = std::sin(double(s->theta()));
    const Dir wo{st * std::cos(double(s->phi())), st * std::sin(double(s->phi())), std::cos(double(s->theta()))};
    // Walk the tree to know each leaf's depth.
    std::vector<int> leaf_depth(s->leaves()->size(), -1);
    std::vector<std::pair<std::uint32_t, int>> stack{{0u, 0}};
    while (!stack.empty()) {
      const auto [node, depth] = stack.back();
      stack.pop_back();
      const std::uint32_t link = s->nodes()->Get(node)->link();
      if (link & 0x80000000u) leaf_depth[link & 0x7fffffffu] = depth;
      else for (std::uint32_t k = 0; k < 4; ++k) stack.push_back({link + k, depth + 1});
    }
    bool depth_limited = false;
    for (std::uint32_t i = 0; i < s->leaves()->size(); ++i) {
      const fb::Leaf* leaf = s->leaves()->Get(i);
      const double volume = double(leaf->width()) * leaf->height() * leaf->bound();
      if (volume > 0 && n_max * leaf->integral() < volume) {
        EXPECT_EQ(leaf_depth[i], max_depth) << "a leaf above the depth limit accepts less than 1/n_max";
        depth_limited = true;
      }
      if (double(leaf->width()) * leaf->height() == 0) continue;  // an empty leaf is never picked
      // 64 probes a leaf, and at least 4096 a slice however few leaves it has.
      const int count = std::max<int>(64, 4096 / int(s->leaves()->size()));
      for (int k = 0; k < count; ++k) {
        const double px = leaf->x0() + rng.next_double() * leaf->width();
        const double py = leaf->y0() + rng.next_double() * leaf->height();
        if (px * px + py * py >= 1) continue;
        const Dir d = disk_to_direction(map, px, py);
        const double g = disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
        ++probes;
        ASSERT_LE(g, double(leaf->bound())) << c.name << " θ=" << s->theta() << " leaf " << i << " of " << s->leaves()->size() << " at (" << px << ", " << py << ") rect " << leaf->x0() << " " << leaf->y0() << " " << leaf->width() << " " << leaf->height();
      }
    }
    const double trials = s->envelope() / s->integral();
    if (!depth_limited) {
      EXPECT_LE(trials, n_max * 1.01) << c.name << " θ=" << s->theta();
    }
  }
  EXPECT_GT(probes, 3000u * data->slices()->size());
}

INSTANTIATE_TEST_SUITE_P(AllModels, Bounds, ::testing::ValuesIn(analytic_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Stress, Bounds, ::testing::ValuesIn(stress_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace brdfbake::test
