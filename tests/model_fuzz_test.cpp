// Random parameter fuzzing: for every model, random valid parameter sets (uniform in each
// range, log-uniform for exponents, RGB triples at random, Lafortune with 1–3 lobes) load,
// bake and sample finitely and consistently, and sets favouring the ranges' ends keep every
// leaf bound; values outside a range are rejected naming the parameter. Fixed seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/model_catalogue.h"
#include "brdfbake/compiler/random_material.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/random.h"
#include "brdfbake/slice_incident.h"
#include "tree/quadtree_builder.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

using compiler::ModelTable;
using compiler::NumericParameter;

// Random valid parameter sets a model, the same for every model, the slow ones included
// (Poulin–Fournier and HTSG take ~1 µs an evaluation: 29 s and 19 s of the first test below on
// one core). The range ends take fewer, and those two fewer still (as many as before: 6, 7).
constexpr int kSets = 300, kRangeEndSets = 50;

int range_end_sets_for(const ModelTable& t) {
  return t.model == ModelId::htsg ? 7 : t.model == ModelId::poulin_fournier ? 6 : kRangeEndSets;
}

// Exponents up to 10⁴ (sharper lobes need a deeper tree than the default depth 5 to keep the
// rejection trials bounded, which sampling tests pay for), or each range's ends a third of the
// time and exponents up to the range's top.
std::string random_entry(const ModelTable& t, int index, detail::Pcg32& rng, bool range_ends = false) {
  compiler::RandomDraw how;
  how.range_ends = range_ends;
  return compiler::random_material_entry(t, t.id + "_" + std::to_string(index), rng, how);
}

// The entry of material `name` (a library lists its materials sorted by name, not as given).
std::string entry_named(const std::vector<std::string>& entries, std::string_view name) {
  const std::string key = "\"name\": \"" + std::string(name) + "\"";
  for (const std::string& e : entries)
    if (e.find(key) != std::string::npos) return e;
  return std::string(name);
}

// The mean trials a sample needs in the material's worst slice (Σ V / ∫ g).
double worst_mean_trials(const Material& m) {
  double worst = 0;
  for (std::size_t i = 0; i < m.slice_count(); ++i) {
    const SliceInfo info = m.slice_info(i);
    if (info.integral > 0) worst = std::max(worst, info.envelope / info.integral);
  }
  return worst;
}

class Fuzz : public ::testing::TestWithParam<std::string> {};

TEST_P(Fuzz, RandomValidParametersBakeAndSampleFinitely) {
  const ModelTable& t = *compiler::find_model_table(GetParam());
  detail::Pcg32 rng(0xf022 + std::hash<std::string>()(t.id));
  std::vector<std::string> entries;
  for (int i = 0; i < kSets; ++i) entries.push_back(random_entry(t, i, rng));
  TempDir dir;
  // Two elevations, two azimuths: what is fuzzed is the model, not the bake resolution.
  auto lib = open_library(bake_json(dir, library_json(entries, R"({"slices": 2, "phi_slices": 4})")));
  ASSERT_EQ(lib->size(), std::size_t(kSets));
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    for (const double theta : {10.0, 50.0, 85.0}) {
      const Vec3 wo = incident(theta, 33);
      for (int k = 0; k < 40; ++k) {
        const BsdfSample s = m.sample(wo, UniformSource(rng));
        const std::string what = std::string(m.name()) + " θ=" + std::to_string(theta);
        // A lobe too sharp for depth 5 (HTSG σ 0.006 µm, τ 66 µm: 1.8·10⁴ mean trials) gives up
        // with probability exp(−kMaxTrials / T) ≈ 3 %, as documented; below T = kMaxTrials / 28
        // (p < 7e-13) a give-up is a bug.
        if (s.status == SampleStatus::too_many_trials && worst_mean_trials(m) > Material::kMaxTrials / 28.0) continue;
        ASSERT_TRUE(s.ok()) << what << " status " << int(s.status) << " " << entry_named(entries, m.name());
        const double length = std::sqrt(double(s.wi.x) * s.wi.x + double(s.wi.y) * s.wi.y + double(s.wi.z) * s.wi.z);
        ASSERT_NEAR(length, 1.0, 1e-6) << what;  // a unit direction above the surface
        ASSERT_GT(s.wi.z, 0.0f) << what;
        ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0) << what;
        ASSERT_TRUE(std::isfinite(s.weight.r) && std::isfinite(s.weight.g) && std::isfinite(s.weight.b)) << what;
        ASSERT_TRUE(s.weight.r >= 0 && s.weight.g >= 0 && s.weight.b >= 0) << what;
        ASSERT_EQ(s.pdf, m.pdf(wo, s.wi)) << what;
      }
    }
  }
}

// Parameters at the ends of their ranges (exponents up to 10⁶, Ward α and Schlick r down to
// 0.001, HTSG's roughest and smoothest surfaces...) keep every bound above g: 16 probes in every
// leaf of a coarse bake (4 elevations, 2 azimuths; every fourth near the leaf's sides,
// probe_fractions). Crests thinner than the evaluation image's spacing were found this way (Ward
// αx 0.001: probes 2 600× over a leaf bound), and a lobe confined to the horizon (Lafortune).
TEST_P(Fuzz, ParametersAtTheirRangesEndsKeepEveryBound) {
  const ModelTable& t = *compiler::find_model_table(GetParam());
  detail::Pcg32 rng(0xe2d5 + std::hash<std::string>()(t.id));
  const int sets = range_end_sets_for(t);
  std::vector<std::string> entries;
  for (int i = 0; i < sets; ++i) entries.push_back(random_entry(t, i, rng, /*range_ends=*/true));
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json(entries, R"({"slices": 4, "phi_slices": 2})")));
  ASSERT_EQ(lib->size(), std::size_t(sets));
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
    const auto map = static_cast<DiskMap>(data->settings()->disk_map());
    for (const fb::Slice* s : *data->slices()) {
      const Dir wo = fb::slice_incident(s->theta(), s->phi()).wo;
      // A slice stored black (compiler::kLeastPeak) bounds nothing; g must be below that there.
      const bool black = s->envelope() == 0;
      for (const fb::Leaf* leaf : *s->leaves())
        for (int k = 0; k < 16; ++k) {
          double px, py;
          double u, v;
          probe_fractions(rng.next_double(), rng.next_double(), k, &u, &v);
          fb::leaf_point(*leaf, u, v, &px, &py);
          if (px * px + py * py >= 1) continue;
          fb::at_point_and_mirror(s->half(), px, py, [&](double x, double y) {  // a half's mirror too
            const Dir d = disk_to_direction(map, x, y);
            const double g = disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
            EXPECT_LE(g, black ? compiler::kLeastPeak : double(leaf->bound()))
                << entry_named(entries, m.name()) << " θ " << s->theta() << " φ " << s->phi() << " at (" << x << ", " << y
                << ")" << (black ? " (a slice stored black)" : "");
          });
          if (HasFailure()) return;
        }
    }
  }
}

// The bake's evaluation with wo fixed (BrdfModel::Incident: what a model computes from wo alone,
// computed once a slice) gives f bit for bit as evaluating (wi, wo) afresh, for random
// parameters, RGB among them (per-channel values, the single luminance model), directions from
// the normal to grazing, and wi below the horizon.
TEST_P(Fuzz, FixedIncidentEvaluationMatchesAFreshOne) {
  const ModelTable& t = *compiler::find_model_table(GetParam());
  detail::Pcg32 rng(0x1c1d + std::hash<std::string>()(t.id));
  std::vector<std::string> entries;
  for (int i = 0; i < 40; ++i) entries.push_back(random_entry(t, i, rng));
  TempDir dir;
  write_text(dir.path("library.json"), library_json(entries));
  const auto specs = compiler::load_material_library(dir.path("library.json"), {});
  auto direction = [&](double min_z) {
    const double z = min_z + (1 - min_z) * rng.next_double(), r = std::sqrt(1 - z * z), p = 2 * kPi * rng.next_double();
    return Dir{r * std::cos(p), r * std::sin(p), z};
  };
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const BrdfModel brdf = compiler::make_brdf(specs[i]);
    for (int w = 0; w < 8; ++w) {
      const Dir wo = direction(w == 0 ? 0.999999 : 1e-4);
      const BrdfModel::Incident at = brdf.incident(wo);
      for (int k = 0; k < 64; ++k) {
        const Dir wi = direction(k % 16 == 0 ? -1.0 : 1e-4);
        ASSERT_EQ(brdf.eval_luminance(wi, at), brdf.eval_luminance(wi, wo)) << entries[i] << " wo.z " << wo.z << " wi.z " << wi.z;
      }
    }
  }
}

TEST_P(Fuzz, ValuesOutsideARangeAreRejectedNamingTheParameter) {
  const ModelTable& t = *compiler::find_model_table(GetParam());
  TempDir dir;
  const std::string path = dir.path("library.json");
  for (const NumericParameter& p : t.numeric)
    for (const double bad : {p.lo - 1 - std::fabs(p.lo), p.hi + 1 + std::fabs(p.hi)}) {
      std::ostringstream entry;
      entry.precision(17);
      entry << R"({"name": "x", "model": ")" << t.id << R"(", "params": {")" << p.name << "\": " << bad << "}}";
      write_text(path, library_json({entry.str()}));
      try {
        compiler::load_material_library(path, {});
        ADD_FAILURE() << t.id << "." << p.name << " = " << bad << " was accepted";
      } catch (const compiler::InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("'" + p.name + "'"), std::string::npos) << what;
        EXPECT_NE(what.find("out of range"), std::string::npos) << what;
        EXPECT_NE(what.find("library.json"), std::string::npos) << what;
      }
    }
}

// A lobe cut off where its cosine changes sign jumps there below exponent 1 (see
// cut_lobe_exponent): such exponents are refused, naming the parameter.
TEST(FuzzCutLobes, ExponentsBelowOneAreRejected) {
  TempDir dir;
  const std::string path = dir.path("library.json");
  for (const char* entry : {R"({"name": "x", "model": "phong", "params": {"n": 0.5}})", R"({"name": "x", "model": "lewis", "params": {"n": 0}})",
                            R"({"name": "x", "model": "poulin_fournier", "params": {"n": 0.9}})",
                            R"({"name": "x", "model": "lafortune", "params": {"lobes": [{"cx": -1, "cy": -1, "cz": 1, "n": 0.5}]}})"}) {
    write_text(path, library_json({entry}));
    try {
      compiler::load_material_library(path, {});
      ADD_FAILURE() << entry << " was accepted";
    } catch (const compiler::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("n' = "), std::string::npos) << e.what();  // 'n', or Lafortune's 'lobes[0].n'
      EXPECT_NE(std::string(e.what()).find("out of range [1,"), std::string::npos) << e.what();
    }
  }
}

// Lafortune lobes whose g at normal incidence stays below compiler::kLeastPeak everywhere (the
// range-ends test above drew it with another seed): the θ 0 slice is stored black, and g there,
// positive but astronomically small at one of the lobes' edges, is below that threshold, so the
// range-ends test's probes compare it with the threshold, not with the black leaf's bound 0.
TEST(FuzzLafortune, ASliceStoredBlackHasGBelowTheLeastPeak) {
  const std::string entry =
      R"({"name": "lafortune_12", "model": "lafortune", "params": {"rho_d": 0, "lobes": [)"
      R"({"cx": 0.26982918404974043, "cy": 0.39065889129415154, "cz": 0.2567748399451375, "n": 92.008601293886173, "rho_s": 7.3142858008728711}, )"
      R"({"cx": 0.74745820323005319, "cy": -0.47322704899124801, "cz": -1.3479616544209421, "n": 4.9568051758419012, "rho_s": 1174.7066553285183}, )"
      R"({"cx": -1.2174340125638992, "cy": -0.34295266005210578, "cz": -1.0855494509451091, "n": 1, "rho_s": 363.25565691938232}]}})";
  TempDir dir;
  auto lib = open_library(bake_json(dir, library_json({entry}, R"({"slices": 4, "phi_slices": 2})")));
  const Material& m = lib->material(0);
  const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  const auto map = static_cast<DiskMap>(data->settings()->disk_map());
  const fb::Slice* s = data->slices()->Get(0);
  ASSERT_EQ(s->theta(), 0.0f);
  EXPECT_EQ(s->envelope(), 0.0);
  EXPECT_EQ(s->integral(), 0.0);
  const Dir wo = fb::slice_incident(s->theta(), s->phi()).wo;
  const Dir d = disk_to_direction(map, -0.10935881035402417, 0.70998890185728669);
  const double g = disk_function_value(map, d, m.brdf().eval_luminance(d, wo));
  EXPECT_GT(g, 0.0);
  EXPECT_LT(g, compiler::kLeastPeak);
  EXPECT_GT(data->slices()->Get(data->slices()->size() - 1)->envelope(), 0.0);  // not all of it black
}

TEST(FuzzLafortune, ALobeWhosePeakOverflowsIsRejectedNamingTheLobe) {
  TempDir dir;
  const std::string path = dir.path("library.json");
  write_text(path, library_json({R"({"name": "x", "model": "lafortune", "params": {"lobes": [{"cx": -1, "cy": -1, "cz": 1, "n": 5}, {"cx": 3, "cy": 1, "cz": 1, "n": 10000}]}})"}));
  try {
    compiler::load_material_library(path, {});
    ADD_FAILURE() << "accepted";
  } catch (const compiler::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lobes[1]"), std::string::npos) << e.what();
  }
}

std::vector<std::string> analytic_models() {
  std::vector<std::string> out;
  for (const ModelTable& t : compiler::model_tables())
    if (t.model != ModelId::merl) out.push_back(t.id);
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllModels, Fuzz, ::testing::ValuesIn(analytic_models()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace brdfbake::test
