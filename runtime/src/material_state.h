// What an opened material keeps: views into its MaterialData and per-slice constants.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/models.h"
#include "brdfbake/runtime.h"
#include "alias_table.h"
#include "mapped_file.h"
#include "nearest_azimuth.h"
#include "nearest_elevation.h"

namespace brdfbake {

namespace detail {

// Constants of one slice, computed once at open so the hot path only multiplies. Two cache
// lines: what the slice choice and a trial's pick read first come first.
struct alignas(64) SliceState {
  const AliasSlot* alias = nullptr;  // one slot a leaf, in Material::State::alias
  // The leaves as sampling picks them (Material::State::sampled_leaves): largest volume first,
  // bounds matched to the alias table's integer shares (library.cpp, build_alias_tables).
  const fb::Leaf* leaves = nullptr;
  std::uint32_t leaf_count = 0;  // of those: the stored leaves with volume (all, if none has)
  DiskMap map = DiskMap::projected;
  double cos_phi = 1, sin_phi = 0;
  double integral = 0;
  // A half slice (fb::SliceHalf) mirrors a trial's point across x = 0 (fold_x = 1) or y = 0
  // (fold_y = 1) on a coin; both 0 for a whole one. Numbers, not a flag: the trial applies
  // them without a branch that would mispredict on every other coin.
  double fold_x = 0, fold_y = 0;
  Dir wo;  // the slice's incident direction
  // What f computes from wo alone, for models that keep it (BrdfModel::has_incident), in
  // Material::State::incidents; else null and f takes wo. Every trial evaluates f against its
  // slice's wo: Poulin–Fournier's arcs seen from wo were an arctangent, an arcsine and a
  // square root of every trial.
  const BrdfModel::Incident* incident = nullptr;
  double inv_integral = 0;
  // Σ V of `leaves` (their bounds as sampling uses them): the file's envelope, or half of it for
  // a half, raised by at most 1/65535 (build_alias_tables in library.cpp).
  double kept_envelope = 0;
  // Σ V over the whole disk: a half's mirror has the same volume.
  double envelope() const { return kept_envelope * (1 + fold_x + fold_y); }
};
static_assert(sizeof(SliceState) == 128, "two cache lines");

// Up to four slices (two elevations × two azimuths) whose mixture serves one wo, each with the
// map about the normal that carries the slice's incident azimuth onto wo's. Where the slices
// serve the mirror image of wo across the material's symmetry axis, directions cross that
// mirror on the way in and out, and the map includes it.
// Only the first `count` entries are set: filling all four cost 1 % of a sample (blue Ward).
struct SliceMixture {
  int count = 0;
  int slice[4];
  double weight[4];
  // Row-major 2 × 2 maps of (x, y) from each slice's frame to the caller's: the turn onto wo's
  // azimuth, then the mirror where the mixture serves the image. Both are orthogonal, so the
  // transpose maps back. One product a direction either way, in place of a branch on the
  // mirror (which changes from sample to sample) and a rotation (docs/performance.md).
  double to_caller[4][4];
};

// What SliceSampler::one_evaluation adds to a slice: each leaf's density on the disk (the
// probability of a draw in it over its area, over the probability that a draw lands in the
// disk), in sampling order for sample() and in stored order for pdf(), which finds a point's
// leaf by its stored nodes (library.cpp, build_one_evaluation).
struct OneEvaluationSlice {
  const fb::Node* nodes = nullptr;
  const fb::Leaf* stored_leaves = nullptr;  // as the file stores them, which `nodes` name
  fb::SliceHalf half = fb::SliceHalf::whole;
  const float* sampled_density = nullptr;  // of SliceState::leaves[i]
  const float* stored_density = nullptr;   // of stored_leaves[k]
};

}  // namespace detail

struct Material::State {
  std::string name;
  BrdfModel brdf;
  std::uint64_t content_hash = 0;
  int theta_slices = 0, phi_slices = 1;
  double slices_per_radian = 0, phi_step = 0, phi_period = 0;  // of θ: slices_per_radian = theta_slices / (π/2)
  bool phi_mirror = false;
  bool blend_slices = false;  // SliceChoice::blend, else the nearest slice alone
  bool one_evaluation = false;  // SliceSampler::one_evaluation, else rejection
  detail::NearestElevation nearest_theta;
  // The nearest azimuth without an angle, where the symmetry is a half turn and a mirror.
  bool half_turn_mirror = false;
  detail::NearestAzimuth nearest_phi;
  // The symmetry axis' azimuth, reduced into (−period, period) for the hot path. The reciprocals
  // of the period and of the slice step: products, not divisions, place wo's azimuth.
  double phi_origin = 0;
  double inv_phi_period = 0, inv_phi_step = 0;
  std::vector<detail::SliceState> slices;
  std::vector<detail::AliasSlot> alias;  // every slice's alias table, back to back
  std::vector<fb::Leaf> sampled_leaves;   // every slice's SliceState::leaves, back to back
  std::vector<BrdfModel::Incident> incidents;  // one a slice where the model keeps one (SliceState::incident)
  std::vector<detail::OneEvaluationSlice> one_evaluation_slices;  // with one_evaluation only
  std::vector<float> leaf_densities;  // their densities, back to back
  std::vector<double> coefficients;   // the model's, which `brdf` may borrow (Lafortune's lobes)
  std::vector<SliceInfo> infos;       // slice_info(), as the file records it
  // The MaterialData while the material is opened, and after it where sampling still reads it
  // (SliceSampler::one_evaluation's pdf descends its nodes) or where it is the mapped file's
  // (a raw section, whose pages are let go); else null, and section_data() inflates it again.
  const fb::MaterialData* data = nullptr;
  const std::uint8_t* section = nullptr;
  std::size_t section_size = 0;
  // Where section_data() finds the section again (library.cpp, reload_section).
  const fb::MaterialEntry* entry = nullptr;
  const std::uint8_t* stored = nullptr;  // as stored, in the mapped file
  const detail::MappedFile* file = nullptr;
  mutable std::once_flag reload_once;
  mutable std::unique_ptr<std::uint64_t[]> reloaded;  // the section inflated again
};

namespace detail {
// The section of a material whose inflated copy was let go after open, inflated and checked
// again on the first call (thread-safe); nullptr where that fails (memory, a changed file).
const std::uint8_t* reload_section(const Material::State& st) noexcept;
}  // namespace detail

}  // namespace brdfbake
