// brdfbake runtime: open a baked file, look materials up, sample directions ∝ f_r · cos.
//
// Lifetimes: a Library owns its memory-mapped file and the inflated sections; every Material
// pointer it hands out stays valid until the Library is closed, moved from or destroyed.
// Threads: after open() returns, every const call may run concurrently from any thread.
// Memory: open() allocates, and so does a lazy library's first find() of a material; sample /
// pdf / eval / sample_batch never allocate, never throw.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "brdfbake/model_id.h"
#include "brdfbake/vec.h"

namespace brdfbake {

class BrdfModel;  // brdfbake/models.h: the evaluators, for tools that call them directly

// The format version this runtime reads; files of another version are refused at open.
// 6: every section and the directory carry an XXH3-64 checksum, checked as they are loaded.
// 7: the sections follow the directory instead of lying inside it (schema/baked_library.fbs);
//    a measured table's lookup at normal incidence reads one φd bin (models/merl.h).
// 8: a measured table may be stored in half precision.
// 9: measured tables have sections of their own, one shared by every material that names it.
inline constexpr std::uint32_t kFormatVersion = 9;

enum class SampleStatus : std::uint8_t {
  ok = 0,
  below_horizon,       // wo.z <= 0 (or not finite): nothing is reflected
  no_energy,           // f_r is zero for this wo everywhere on the hemisphere
  too_many_trials,     // rejection gave up after kMaxTrials (never observed for valid bakes)
  out_of_range,        // f or the pdf exceeds float range (parameters no library allows: a damaged file)
};

struct BsdfSample {
  Vec3 wi;                 // sampled direction toward the light, local frame, unit length
  float pdf = 0;           // solid-angle density of wi, equal to Material::pdf(wo, wi)
  Rgb f;                   // f_r(wo, wi)
  Rgb weight;              // f_r · cos θi / pdf: the Monte Carlo weight of the sample
  SampleStatus status = SampleStatus::no_energy;
  std::uint16_t trials = 0;  // rejection trials this sample took
  bool ok() const { return status == SampleStatus::ok; }
};

// A caller-owned generator of uniform numbers in [0, 1), borrowed for one call. Any callable
// `g()` returning a floating-point number in [0, 1) works; it must not throw.
class UniformSource {
 public:
  template <class G>
  explicit UniformSource(G& g) noexcept : state_(&g), next_([](void* s) noexcept { return double((*static_cast<G*>(s))()); }) {}
  double next() const noexcept { return next_(state_); }

 private:
  void* state_;
  double (*next_)(void*) noexcept;
};

// How an incident direction between baked slices is served. Both are exact: pdf() always
// reports the density sample() draws from.
enum class SliceChoice : std::uint8_t {
  // The nearest slice alone: a sample costs its trials plus one f (the weight at the true wo),
  // as a cosine sample does; the pdf jumps where the nearest slice changes.
  nearest = 0,
  // A stochastic choice among the two (anisotropic: four) neighbours with the mixture pdf: a pdf
  // continuous in wo and a lower weight variance for lobes narrower than the slice spacing, at
  // one more f per neighbour.
  blend,
};

// How a slice draws wi. Both are exact: pdf() reports the density sample() draws from.
enum class SliceSampler : std::uint8_t {
  // Rejection in the leaves: wi ∝ f · cos of the slice, so the weight is the slice's albedo
  // (times f at wo over f at the slice's wo); a sample costs its mean trials' f plus one.
  rejection = 0,
  // One evaluation: a leaf by its alias table and a uniform point in it, no rejection. The
  // density is piecewise constant (∝ the leaf's bound), so the weight varies as f over the
  // bound, up to the slice's envelope (its albedo × mean trials); a sample costs the pick, the
  // point and one f. Open keeps 8 bytes a leaf more, for pdf() to find a point's leaf.
  one_evaluation,
};

struct OpenOptions {
  SliceChoice slice_choice = SliceChoice::nearest;
  SliceSampler sampler = SliceSampler::rejection;
  // The materials a scene needs, by name: only these are inflated, verified and listed (the
  // others cost nothing beyond the file's directory); a name the file lacks fails the open.
  // Empty: every material.
  std::vector<std::string> materials;
  // Lazy: open() checks the directory only; a material is checked and inflated the first time
  // find() looks it up (thread-safe: one thread loads, the others wait), never inside sample,
  // pdf or eval. A damaged section then fails that find(), not the open.
  bool lazy = false;
};

// Per-slice figures, for inspection and tests.
struct SliceInfo {
  float theta = 0, phi = 0;       // incident direction of the slice (radians)
  double integral = 0;            // directional albedo (luminance) at that direction
  double envelope = 0;            // Σ area · bound; envelope / integral = mean trials
  std::uint32_t node_count = 0, leaf_count = 0;  // as stored: a symmetric slice keeps one side of its axis
};

class Material {
 public:
  static constexpr int kMaxTrials = 65535;

  std::string_view name() const noexcept;
  ModelId model() const noexcept;
  // The material's BRDF itself (include brdfbake/models.h to call it).
  const BrdfModel& brdf() const noexcept;
  std::uint64_t content_hash() const noexcept;
  std::size_t slice_count() const noexcept;
  SliceInfo slice_info(std::size_t i) const noexcept;
  int theta_slices() const noexcept;
  int phi_slices() const noexcept;
  SliceChoice slice_choice() const noexcept;
  SliceSampler sampler() const noexcept;
  // The inflated MaterialData FlatBuffer (schema/baked_library.fbs), for tools that read it.
  // Rejection sampling does not keep it after open: the first call inflates it again (thread-
  // safe; it allocates), and returns nullptr if memory runs out or the file changed since.
  const std::uint8_t* section_data() const noexcept;
  std::size_t section_size() const noexcept;

  // Samples wi for the incident direction wo (local frame, unit length) from two uniform
  // numbers in [0,1), for renderers whose samplers hand out dimensions. The first rejection
  // trial uses u0, u1; further trials draw from a generator seeded by a hash of (u, wo), so the
  // result is a deterministic function of (wo, u0, u1).
  BsdfSample sample(Vec3 wo, float u0, float u1) const noexcept;
  // Same distribution, every random number from the caller's generator: 3T + 1 of them for a
  // sample of T trials (the last one drawn ahead for a trial that never came, to prefetch).
  BsdfSample sample(Vec3 wo, UniformSource uniform) const noexcept;
  // The solid-angle density sample() draws wi from (for MIS); 0 where it never samples.
  float pdf(Vec3 wo, Vec3 wi) const noexcept;
  // f_r(wo, wi), with wo normalised as sample() takes it; zero below the horizon or for
  // non-finite input.
  Rgb eval(Vec3 wo, Vec3 wi) const noexcept;
  // Fills out[0..count) with samples for one wo, spread over the leaves in proportion to their
  // probability (paper §3.6) before the rest is drawn independently; every sample has the
  // distribution of sample(). Deterministic for a seed. Returns how many are valid (all of
  // them, or 0 when wo has no energy or is below the horizon).
  std::size_t sample_batch(Vec3 wo, std::uint64_t seed, BsdfSample* out, std::size_t count) const noexcept;

  struct State;  // implementation detail (runtime/src)
  explicit Material(const State* state) noexcept : state_(state) {}

 private:
  const State* state_;
};

class Library {
 public:
  Library() noexcept;
  ~Library();
  Library(Library&&) noexcept;
  Library& operator=(Library&&) noexcept;
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  // Maps and verifies the baked file at `path` (FlatBuffers verifier, then range and alignment
  // checks of every material; compressed sections are inflated here). On failure returns
  // false, leaves the Library closed and sets `error` to one line naming the file, the
  // material and the problem.
  bool open(const std::string& path, std::string* error, const OpenOptions& options = {}) noexcept;
  void close() noexcept;

  // The material called `name`, or nullptr (and, if `error` is given, one line saying why: no
  // such material, or, lazily loaded, what is wrong with its section).
  const Material* find(std::string_view name, std::string* error = nullptr) const noexcept;
  // The materials listed, in name order. material(i) of a lazy library loads it; it must be one
  // that loads (find() says), as an eager open guarantees for all.
  std::size_t size() const noexcept;
  const Material& material(std::size_t i) const noexcept;
  bool lazy() const noexcept;
  // Size of the mapped file in bytes, and of the section material i occupies in it.
  std::size_t file_size() const noexcept;
  std::size_t stored_section_size(std::size_t i) const noexcept;

  struct Impl;
  struct Slot;

 private:
  const Material* loaded(std::size_t i, std::string* error) const noexcept;
  std::unique_ptr<Impl> impl_;
};

}  // namespace brdfbake
