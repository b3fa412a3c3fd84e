// Bounds never undercut g, and the mean trials stay below n_max where the depth allows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/random.h"
#include "brdfbake/slice_incident.h"
#include "brdfbake/compiler/bake.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

// ∫ g over a leaf's rectangle by the 8×8 midpoint rule.
double leaf_integral(const Material& m, DiskMap map, const Dir& wo, const fb::Leaf& leaf) {
  const double w = fb::leaf_width(leaf) / 8, h = fb::leaf_height(leaf) / 8;
  double sum = 0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const double px = fb::leaf_x0(leaf) + (i + 0.5) * w, py = fb::leaf_y0(leaf) + (j + 0.5) * h;
      if (px * px + py * py >= 1) continue;
      const Dir d = disk_to_direction(map, px, py);
      sum += disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
    }
  return sum * w * h;
}

class Bounds : public ::testing::TestWithParam<CatalogueEntry> {};

// The slices of `m`: every probe is within its leaf's bound, every leaf lies in its square, the
// mean trials stay under n_max where the depth allows it, and (`split_only`: baked without
// merging leaves back) every leaf above the depth limit accepts at least 1/n_max of its trials.
void check_slices(const Material& m, const CatalogueEntry& c, bool split_only) {
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  const auto map = static_cast<DiskMap>(data->settings()->disk_map());
  const double n_max = data->settings()->n_max();
  const int max_depth = data->settings()->max_depth();
  detail::Pcg32 rng(2024);
  std::uint64_t probes = 0;
  for (const fb::Slice* s : *data->slices()) {
    const Dir wo = fb::slice_incident(s->theta(), s->phi()).wo;
    // Walk the tree to know each leaf's depth; every leaf's rectangle lies in its square
    // (children x-major: (−,−), (+,−), (−,+), (+,+)), which keeps the rectangles disjoint.
    std::vector<int> leaf_depth(s->leaves()->size(), -1);
    struct Visit {
      std::uint32_t node;
      int depth, ix, iy;
    };
    std::vector<Visit> stack{{0u, 0, 0, 0}};
    while (!stack.empty()) {
      const Visit v = stack.back();
      stack.pop_back();
      const std::uint32_t link = s->nodes()->Get(v.node)->link();
      if (link == fb::kMirrorLink) continue;  // a half's dropped side: the kept leaves mirrored
      if (link & fb::kLeafLinkBit) {
        const std::uint32_t i = link & 0x7fffffffu;
        leaf_depth[i] = v.depth;
        const fb::Leaf& l = *s->leaves()->Get(i);
        const double size = 2.0 / (1 << v.depth), x0 = -1 + v.ix * size, y0 = -1 + v.iy * size;
        EXPECT_TRUE(fb::leaf_x0(l) >= x0 && fb::leaf_x0(l) + fb::leaf_width(l) <= x0 + size && fb::leaf_y0(l) >= y0 &&
                    fb::leaf_y0(l) + fb::leaf_height(l) <= y0 + size)
            << c.name << " θ=" << s->theta() << " leaf " << i << " leaves its square";
      } else {
        for (std::uint32_t k = 0; k < 4; ++k) stack.push_back({link + k, v.depth + 1, 2 * v.ix + int(k & 1), 2 * v.iy + int(k >> 1)});
      }
    }
    bool depth_limited = false;
    for (std::uint32_t i = 0; i < s->leaves()->size(); ++i) {
      const fb::Leaf* leaf = s->leaves()->Get(i);
      const double volume = fb::leaf_volume(*leaf);
      // The leaf's integral by an 8×8 midpoint rule (the file keeps no per-leaf integral): a
      // leaf above the depth limit must accept at least 1/n_max of its trials, up to 5 % for
      // the difference between this rule and the builder's evaluation image.
      const double integral = leaf_integral(m, map, wo, *leaf);
      if (split_only && volume > 0 && n_max * integral * 1.05 < volume) {
        EXPECT_EQ(leaf_depth[i], max_depth) << c.name << " θ=" << s->theta() << " leaf " << i << ": above the depth limit it accepts less than 1/n_max";
      }
      if (volume > 0 && n_max * integral < volume * 1.05 && leaf_depth[i] == max_depth) depth_limited = true;
      // An empty leaf is never picked, so g must be 0 wherever it lies inside the disk: it is
      // probed like the others.
      // Stored at bfloat16 precision (rounded up), so that zstd drops the low half of every bound.
      std::uint32_t bits;
      const float bound = leaf->bound();
      std::memcpy(&bits, &bound, sizeof bits);
      EXPECT_EQ(bits & 0xffffu, 0u) << c.name << " θ=" << s->theta() << " leaf " << i << " bound " << bound;
      // 64 probes a leaf, and at least 4096 a slice however few leaves it has (probe_fractions:
      // every fourth near the rectangle's sides).
      const int count = std::max<int>(64, 4096 / int(s->leaves()->size()));
      for (int k = 0; k < count; ++k) {
        double px, py;
        double u, v;
        probe_fractions(rng.next_double(), rng.next_double(), k, &u, &v);
        fb::leaf_point(*leaf, u, v, &px, &py);
        if (px * px + py * py >= 1) continue;
        // A half slice's leaf bounds its mirror image too, where the runtime also samples.
        fb::at_point_and_mirror(s->half(), px, py, [&](double x, double y) {
          const Dir d = disk_to_direction(map, x, y);
          const double g = disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
          ++probes;
          EXPECT_LE(g, double(leaf->bound())) << c.name << " θ=" << s->theta() << " leaf " << i << " of " << s->leaves()->size() << " at (" << x << ", " << y << ") rect " << fb::leaf_x0(*leaf) << " " << fb::leaf_y0(*leaf) << " " << fb::leaf_width(*leaf) << " " << fb::leaf_height(*leaf);
        });
        if (::testing::Test::HasFailure()) return;
      }
    }
    if (s->integral() == 0) {  // f = 0 at every wi (a horizon lobe at normal incidence): nothing to pick
      EXPECT_EQ(s->envelope(), 0.0) << c.name << " θ=" << s->theta();
      continue;
    }
    const double trials = s->envelope() / s->integral();
    if (!depth_limited) {
      EXPECT_LE(trials, n_max * 1.01) << c.name << " θ=" << s->theta();
    }
  }
  EXPECT_GT(probes, 2000u * data->slices()->size());  // those near the sides fall outside the disk more often
}

TEST_P(Bounds, NoProbeExceedsItsLeafBoundAndTrialsStayUnderNMax) {
  const CatalogueEntry& c = GetParam();
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({c.json}, R"({"slices": 30})")));
  // The same bake without merging leaves back: the split alone, whose leaves each meet n_max.
  std::vector<compiler::MaterialSpec> specs = compiler::load_material_library(dir.path("library.json"), {});
  for (compiler::MaterialSpec& spec : specs) spec.settings.merge_budget = 0;
  compiler::bake_library(specs, dir.path("split.brdfbake"), {});
  auto split = open_library(dir.path("split.brdfbake"));
  check_slices(split->material(0), c, true);
  check_slices(lib->material(0), c, false);
  if (HasFailure()) return;
  // Merging costs at most merge_budget of each slice's envelope.
  const double budget = compiler::BakeSettings{}.merge_budget;
  std::uint32_t leaves = 0, split_leaves = 0;
  for (std::size_t k = 0; k < lib->material(0).slice_count(); ++k) {
    const SliceInfo merged = lib->material(0).slice_info(k), alone = split->material(0).slice_info(k);
    EXPECT_LE(merged.envelope, alone.envelope * (1 + budget) * (1 + 1e-6)) << c.name << " slice " << k;
    EXPECT_GE(merged.envelope, alone.envelope * (1 - 1e-6)) << c.name << " slice " << k;
    leaves += merged.leaf_count, split_leaves += alone.leaf_count;
  }
  EXPECT_LE(leaves, split_leaves) << c.name;
}

// Lafortune lobes with cz < 0, alive only in a band along the horizon (compiler::hugs_horizon):
// the range-ends fuzzing's lobe (g 4 200× a leaf bound at cos θ 0.002 before horizon_sup), a
// sharper one, and RGB channels with different lobes (the luminance of the channels' sups).
const std::vector<CatalogueEntry>& horizon_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"lafortune_horizon_band", R"({"name": "lafortune_horizon_band", "model": "lafortune", "params": {"rho_d": 0, "lobes": [{"cx": -0.44, "cy": 0.04, "cz": -0.69, "n": 2.1, "rho_s": 1810}]}})", true},
      {"lafortune_horizon_sharp", R"({"name": "lafortune_horizon_sharp", "model": "lafortune", "params": {"rho_d": 0.01, "lobes": [{"cx": -1, "cy": -0.8, "cz": -20, "n": 8, "rho_s": 10}]}})", true},
      {"lafortune_horizon_rgb", R"({"name": "lafortune_horizon_rgb", "model": "lafortune", "params": {"rho_d": [0, 0.01, 0], "lobes": [{"cx": [-0.44, 0.5, -0.3], "cy": 0.04, "cz": [-0.69, 0.9, -0.2], "n": [2.1, 20, 5], "rho_s": [1810, 1, 400]}]}})", true},
  };
  return all;
}

// Ward crests a little wider than Ward::kCrestAlpha's first value (0.01), found by a random
// campaign (48 probes a leaf): αy 0.0105 left g 6–13 % over leaf bounds at 13°, αy 0.020 2.8 %
// (each at its own slices, depth and n_max, as the campaign drew them).
const std::vector<CatalogueEntry>& narrow_crest_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"ward_balanced_alpha_y_0_0105", R"({"name": "ward_balanced_alpha_y_0_0105", "model": "ward", "slices": 7, "max_depth": 3, "n_max": 2.0528806035462415, "params": {"rho_d": 0.8596943191875801, "rho_s": 0.005139618763112999, "alpha_x": 0.6877024239828496, "alpha_y": 0.010524987931242506, "variant": "balanced"}})", true},
      {"ward_balanced_alpha_y_0_020", R"({"name": "ward_balanced_alpha_y_0_020", "model": "ward", "slices": 11, "max_depth": 4, "n_max": 1.7378994531734895, "params": {"rho_d": 0.9122719979391031, "rho_s": 0.05235966244881338, "alpha_x": 0.3513713023845841, "alpha_y": 0.020081841409176057, "variant": "balanced"}})", true},
  };
  return all;
}

// Points where a campaign's probes found g over the bound of the leaf holding them (each
// material at its own slices, depth and n_max): crests below the first crest thresholds
// (Ashikhmin–Shirley's exponent 2·10⁴, Poulin–Fournier's n 2·10⁴), Ashikhmin–Shirley's tent
// along cos θi = cos θo, a Poulin–Fournier lobe step below the first narrow-lobe threshold and
// Beard–Maxwell's retro-reflection cusp. The bound of every leaf whose rectangle holds such a
// point must now cover g there. Before: 82.53 against 73.5, 0.08207 against 0.07861, 0.4925 and
// 0.4921 against 0.4883, 2.126 against 2.109, 0.03658 against 0.03516, 34.05 against 27.5 and
// 8.220 against 7.469.
TEST(CampaignFindings, PointsAProbeFoundOverTheirLeafBoundAreBoundedNow) {
  static constexpr const char* kPoulinFournierN2022 =
      R"({"name": "m", "model": "poulin_fournier", "slices": 7, "max_depth": 5, "n_max": 2.736317927162518, "phi_slices": 12, "params": {"kd": 0.9645828680261349, "ks": 0.01680454797000353, "n": 2022.377692150676, "spacing": 0.009355181155008448, "height": -0.18338360523091868, "tangent_deg": 174.77631107191942}})";
  struct Found {
    const char* entry;
    float theta, phi;
    double px, py;
  };
  const Found found[] = {
      {R"({"name": "m", "model": "ashikhmin_shirley", "slices": 12, "max_depth": 6, "n_max": 3.9941199015272826, "params": {"rd": 0.07082686969127316, "rs": 0.7858859029747912, "nu": 11110.207419761331, "nv": 2353.8911221069807}})",
       1.4399f, 1.1781f, -0.373050426, -0.906250000},
      {R"({"name": "m", "model": "ashikhmin_shirley", "slices": 9, "max_depth": 4, "n_max": 2.6887058102407564, "params": {"rd": 0.9529913883664872, "rs": 0.02130425872974341, "nu": 14.374281806870497, "nv": 11245.141241785197}})",
       0.1745f, 0.7854f, -0.875000109, -0.108916863},
      {kPoulinFournierN2022, 0.0f, 3.0504f, -0.047767075, -0.506314490},
      {kPoulinFournierN2022, 0.0f, 4.0976f, -0.049826534, -0.500652651},
      // Ashikhmin–Shirley's tent along cos θi = cos θo (its max(cos θi, cos θo)), at 78.75°.
      {R"({"name": "m", "model": "ashikhmin_shirley", "slices": 8, "phi_slices": 12, "max_depth": 4, "n_max": 1.3051412075757982, "params": {"rd": [0.12102753994986415, 0.24419476184993982, 0.31471074558794498], "rs": 0.38594833039678633, "nu": 31.359233517127091, "nv": 3.0937429671382461}})",
       1.3744f, 0.0f, -0.888240817, 0.125000119},
      // A lobe-centre step below the first narrow-lobe threshold (n 2 256 < 3000), just above a leaf's lower side.
      {R"({"name": "m", "model": "poulin_fournier", "slices": 9, "phi_slices": 12, "max_depth": 6, "n_max": 3.4487301108078103, "params": {"kd": 0.023801779141649604, "ks": [0.65307604405097663, 0.39582465915009379, 0.25122469291090965], "n": 2256.3670134247445, "spacing": [92.760935006663203, 41.567291272804141, 14.475864451378584], "height": -0.47084835492772981, "tangent_deg": -338.60999800264835}})",
       0.1745f, -5.3863f, -0.474879844, 0.875000006},
      // Beard–Maxwell's retro-reflection cusp at wi = wo, about τ wide, on the incidence plane.
      {R"({"name": "m", "model": "beard_maxwell", "slices": 6, "phi_slices": 4, "max_depth": 4, "n_max": 3.6024728468270046, "params": {"n": [4.8879916605795728, 11.398587974717374, 14.495716405136044], "k": 9.9811465013772249, "rho_fs": 85.762289678677917, "sigma_deg": 42.946896017971454, "tau_deg": 0.39681017166003585, "omega_deg": [23.13223968357779, 46.806545422873455, 86.437868870350073], "rho_d": 0.77401070715859532, "rho_v": 0.35248142760246992}})",
       0.7854f, 0.0f, 0.538828729, 0.000000331},
      {R"({"name": "m", "model": "beard_maxwell", "slices": 12, "phi_slices": 8, "max_depth": 4, "n_max": 1.5880947887199, "params": {"n": [5.2188130692462433, 11.620302937121595, 0.1610891868104227], "k": 3.203012952581048, "rho_fs": 16.721721645444632, "sigma_deg": 41.590026786271487, "tau_deg": [5.7993794605135918, 0.17287073889747262, 62.496621343307197], "omega_deg": 53.738564300376453, "rho_d": [0.69703806680627167, 0.076763640390709043, 0.44139988510869443], "rho_v": 0.74878153903409839}})",
       0.7854f, 0.0f, 0.540183844, -0.000000109},
  };
  // Each material baked once, for all its points.
  struct Baked {
    TempDir dir;
    std::unique_ptr<Library> library;
  };
  std::map<std::string, Baked> baked;
  for (const Found& f : found) {
    Baked& b = baked[f.entry];
    if (!b.library) b.library = open_library(bake_json(b.dir, library_json({f.entry})));
    const Material& m = b.library->material(0);
    const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
    const auto map = static_cast<DiskMap>(data->settings()->disk_map());
    int holding = 0;
    for (const fb::Slice* s : *data->slices()) {
      if (std::fabs(s->theta() - f.theta) > 1e-4f || std::fabs(s->phi() - f.phi) > 1e-4f) continue;
      const Dir wo = fb::slice_incident(s->theta(), s->phi()).wo;
      const Dir d = disk_to_direction(map, f.px, f.py);
      const double g = disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
      double px = f.px, py = f.py;  // in a half slice, the kept leaf whose mirror holds the point
      fb::fold_onto_kept_side(s->half(), &px, &py);
      for (const fb::Leaf* leaf : *s->leaves()) {
        const double x0 = fb::leaf_x0(*leaf), y0 = fb::leaf_y0(*leaf);
        if (px < x0 || px > x0 + fb::leaf_width(*leaf) || py < y0 || py > y0 + fb::leaf_height(*leaf)) continue;
        ++holding;
        EXPECT_LE(g, double(leaf->bound())) << f.entry << " at (" << f.px << ", " << f.py << ")";
      }
    }
    EXPECT_GE(holding, 1) << f.entry;
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, Bounds, ::testing::ValuesIn(analytic_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Stress, Bounds, ::testing::ValuesIn(stress_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Crests, Bounds, ::testing::ValuesIn(crest_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(NarrowCrests, Bounds, ::testing::ValuesIn(narrow_crest_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Horizon, Bounds, ::testing::ValuesIn(horizon_catalogue()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace brdfbake::test
