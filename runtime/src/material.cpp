// Material: slice choice for any incident direction, sample / pdf / eval / batch.
//
// Incident directions between slices: wo falls between elevations θ_k and θ_k+1 (and, for
// anisotropic materials, azimuths φ_j and φ_j+1). With SliceChoice::blend, sample() picks one
// of those slices with the bilinear weight w_s, rotates it about the normal onto wo's azimuth,
// and samples it exactly; the density of the result is the mixture
//   pdf(wi) = Σ_s w_s · f(R_s⁻¹ wi, u_s) cos θi / I_s,
// which pdf() evaluates term by term. SliceChoice::nearest rounds the bilinear weights to the
// nearest corner, leaving one term, which the accepting trial has already computed. Either
// way the density reported is the one drawn from, so the weight f(wo, wi) cos θi / pdf(wi) is
// unbiased for every wo.
// Anisotropic materials store azimuths over one symmetry cell only: with a half-turn period
// and a mirror axis (BakeSettings.phi_mirror), a wo in the cell's mirrored half is served by
// its mirror image, and the sampled wi is mirrored back.
#include <algorithm>
#include <cmath>

#include "brdfbake/runtime.h"
#include "material_state.h"
#include "brdfbake/random.h"
#include "brdfbake/slice_half.h"
#include "slice_sampler.h"

namespace brdfbake {
namespace {

using detail::SliceMixture;
using detail::SliceState;

bool above_horizon(const Vec3& w) { return std::isfinite(w.x) && std::isfinite(w.y) && w.z > 0 && std::isfinite(w.z); }
bool finite(float v) { return std::isfinite(v); }
bool finite(const Rgb& c) { return finite(c.r) && finite(c.g) && finite(c.b); }

// wo at unit length for f (sample, batch and eval take it the same way, so that a sample's
// weight is eval · cos / pdf): one division and three products, where normalize() divides
// three times. above_horizon() has checked wo, so its length is positive.
Dir unit_incident(const Vec3& wo) {
  const Dir d = to_dir(wo);
  const double k = 1 / std::sqrt(dot(d, d));
  return {d.x * k, d.y * k, d.z * k};
}

// atan2(y, x) within 2.3e-5 rad: Abramowitz & Stegun 4.4.47 on the octant where the ratio is
// ≤ 1, scaled to be exact at 1, so that it is continuous, increasing in the angle and exact
// at multiples of π/4. It only places wo between slices: the mixture weights must be one fixed
// function of wo, shared by sample() and pdf(), not an exact one (the rotations onto wo's
// azimuth use wo itself). libm's atan2 was a fifth of the time of a Lambert sample.
double coarse_atan2(double y, double x) {
  constexpr double c1 = 0.9998660, c3 = -0.3302995, c5 = 0.1801410, c7 = -0.0851330, c9 = 0.0208351;
  constexpr double to_exact = (kPi / 4) / (c1 + c3 + c5 + c7 + c9);
  const double ax = std::fabs(x), ay = std::fabs(y), big = std::max(ax, ay);
  if (!(big > 0)) return 0.0;
  const double a = std::min(ax, ay) / big, a2 = a * a;
  double t = to_exact * a * (c1 + a2 * (c3 + a2 * (c5 + a2 * (c7 + a2 * c9))));
  if (ay > ax) t = kPi / 2 - t;
  if (x < 0) t = kPi - t;
  return y < 0 ? -t : t;
}

// Which azimuth slices serve wo's azimuth, and with which weights. Without a mirror the
// slices repeat with the period; with one, an azimuth in the second half of the period is
// served by its mirror image, which lies in the first half the slices cover.
void azimuth_weights(const Material::State& m, const Dir& wo, int* j0, int* j1, double* t, bool* mirrored) {
  *j0 = *j1 = 0, *t = 0, *mirrored = false;
  if (m.phi_slices <= 1) return;  // isotropic: no azimuth to find
  // The azimuth from the symmetry axis, reduced to [0, period]: it lies within a few periods
  // (|atan2| ≤ π, the origin reduced at open), so truncation does it without libm's fmod.
  double rel = coarse_atan2(wo.y, wo.x) - m.phi_origin;
  rel -= m.phi_period * static_cast<int>(rel * m.inv_phi_period);
  if (rel < 0) rel += m.phi_period;
  if (m.phi_mirror) {
    if (rel > 0.5 * m.phi_period) rel = m.phi_period - rel, *mirrored = true;
    const double px = rel * m.inv_phi_step;
    *j0 = std::min(static_cast<int>(px), m.phi_slices - 2);
    *t = std::clamp(px - *j0, 0.0, 1.0);
    *j1 = *j0 + 1;
  } else {
    const double px = rel * m.inv_phi_step;
    *j0 = std::min(static_cast<int>(px), m.phi_slices - 1);
    *t = px - *j0;
    *j1 = (*j0 + 1) % m.phi_slices;
  }
}

// Adds slice `index` with weight w to the mixture, carried from its azimuth φ_s onto wo's
// azimuth φ (cos_phi, sin_phi); `side` is −1 where the mixture serves wo's mirror image, else 1.
// Slices without energy are left out.
// The map's first column is where the slice's x axis lands: at φ − φ_s for a turn. A mirror
// across the axis at angle o after the turn onto the image's azimuth 2o − φ lands it at
// 2o − (2o − φ − φ_s) = φ + φ_s, whatever o is. The second column is the first turned a quarter,
// and reversed by a mirror. So one sign does what a branch on the mirror did (it mispredicted on
// every other wo, before the first leaf could be fetched), and wo itself is never mirrored
// (docs/performance.md).
void add_component(const Material::State& m, int index, double w, double cos_phi, double sin_phi, double side,
                   SliceMixture* mix) {
  const SliceState& s = m.slices[index];
  if (!(w > 0) || !(s.integral > 0)) return;
  const int c = mix->count++;
  mix->slice[c] = index;
  mix->weight[c] = w;
  const double sin_s = side * s.sin_phi;
  const double x_x = cos_phi * s.cos_phi + sin_phi * sin_s, x_y = sin_phi * s.cos_phi - cos_phi * sin_s;
  double* t = mix->to_caller[c];
  t[0] = x_x, t[1] = -side * x_y, t[2] = x_y, t[3] = side * x_x;
}

// sample() and pdf() must report the same density bit for bit, and a sample reuses the f its
// accepting trial computed as one term of that density. Every value both sides use comes from
// the same out-of-line function applied to the same float direction (inlined copies may be
// compiled differently: at -O2 GCC's vectorised float→double conversion once gave densities up
// to 3e-4 relative apart for an n = 10⁴ lobe).
[[gnu::noinline]] SliceMixture mixture_for(const Material::State& m, const Dir& wo) {
  SliceMixture mix;
  int j0, j1;
  double tp = 0;
  bool mirrored;
  if (!m.blend_slices && m.half_turn_mirror) {
    j0 = j1 = m.nearest_phi(wo.x, wo.y, &mirrored);
  } else {
    azimuth_weights(m, wo, &j0, &j1, &tp, &mirrored);
  }
  const double side = 1 - 2 * double(mirrored);
  // wo's azimuth, found alongside the slice: a mirror keeps |(x, y)| and θ.
  const double rho = std::sqrt(wo.x * wo.x + wo.y * wo.y);
  const double inv_rho = rho > 0 ? 1 / rho : 0.0;
  const double cos_phi = rho > 0 ? wo.x * inv_rho : 1.0, sin_phi = wo.y * inv_rho;
  if (!m.blend_slices) {  // the nearest corner alone
    const int k = m.nearest_theta(wo.x, wo.y, wo.z);
    add_component(m, k * m.phi_slices + (tp < 0.5 ? j0 : j1), 1.0, cos_phi, sin_phi, side, &mix);
    return mix;
  }

  const double tx = coarse_atan2(rho, wo.z) * m.slices_per_radian;
  const int last = m.theta_slices - 1;
  int k = static_cast<int>(tx);
  double t = tx - k;
  if (k >= last) k = last, t = 0;  // beyond the last slice: use it alone
  const int k1 = std::min(k + 1, last);
  add_component(m, k * m.phi_slices + j0, (1 - t) * (1 - tp), cos_phi, sin_phi, side, &mix);
  add_component(m, k1 * m.phi_slices + j0, t * (1 - tp), cos_phi, sin_phi, side, &mix);
  add_component(m, k * m.phi_slices + j1, (1 - t) * tp, cos_phi, sin_phi, side, &mix);
  add_component(m, k1 * m.phi_slices + j1, t * tp, cos_phi, sin_phi, side, &mix);
  double total = 0;
  for (int c = 0; c < mix.count; ++c) total += mix.weight[c];
  const double inv_total = 1 / total;
  for (int c = 0; c < mix.count; ++c) mix.weight[c] *= inv_total;
  return mix;
}

// Picks a mixture component with u and returns u rescaled to [0, 1) within that component.
int pick_component(const SliceMixture& mix, double u, double* u_rest) {
  double lo = 0;
  for (int c = 0; c < mix.count - 1; ++c) {
    if (u < lo + mix.weight[c]) {
      *u_rest = std::min((u - lo) / mix.weight[c], 0x1.fffffffffffffp-1);
      return c;
    }
    lo += mix.weight[c];
  }
  *u_rest = std::clamp((u - lo) / mix.weight[mix.count - 1], 0.0, 0x1.fffffffffffffp-1);
  return mix.count - 1;
}

// f (luminance) of component c's slice at the caller's direction wi, taken into the slice's
// frame (mirrored, where the mixture serves wo's mirror image, and turned).
[[gnu::noinline]] double component_f(const Material::State& m, const SliceMixture& mix, int c, const Vec3& wi) {
  const double* t = mix.to_caller[c];
  const Dir local{t[0] * double(wi.x) + t[2] * double(wi.y), t[1] * double(wi.x) + t[3] * double(wi.y), double(wi.z)};
  const SliceState& s = m.slices[mix.slice[c]];
  return s.incident != nullptr ? m.brdf.eval_luminance(local, *s.incident) : m.brdf.eval_luminance(local, s.wo);
}

// Component c's term w_c f_c cos θi / I_c of the mixture density (the mirror and the turns
// about the normal keep cos θi = wi.z). Products only: inlined anywhere, the same doubles give
// the same term (even fused, the sum it may join starts from 0), so only f stays out of line.
double density_term(const Material::State& m, const SliceMixture& mix, int c, double f, const Vec3& wi) {
  return mix.weight[c] * f * double(wi.z) * m.slices[mix.slice[c]].inv_integral;
}

// The mixture density Σ w_s f_s cos θi / I_s at wi; component `known` (if any) uses known_f,
// which a sample's accepting trial computed with component_f at the same direction. A mixture
// of one term is that term, bit for bit (0 + x = x), which a sample takes without the loop.
[[gnu::noinline]] double mixture_pdf(const Material::State& m, const SliceMixture& mix, const Vec3& wi, int known = -1,
                                     double known_f = 0) {
  double pdf = 0;
  for (int c = 0; c < mix.count; ++c) pdf += density_term(m, mix, c, c == known ? known_f : component_f(m, mix, c, wi), wi);
  return pdf;
}

Vec3 to_vec3(const Dir& d) { return {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)}; }

// A trial's direction as the caller would receive it (float, turned onto wo's azimuth) and f
// of the trial's slice there.
struct Candidate {
  Vec3 wi;
  double f = 0;
};

// Acceptance of trial point `local` (slice frame) of component c with height u · M_i: g is
// taken at the float direction the caller receives rather than at the point itself (they are
// within float rounding: a change of the density far below what any test resolves), so the
// accepted f is exactly the term mixture_pdf computes there and need not be evaluated again.
bool accept(const Material::State& m, const SliceMixture& mix, int c, const Dir& local, double height, Candidate* out) {
  const double* t = mix.to_caller[c];
  out->wi = to_vec3({t[0] * local.x + t[1] * local.y, t[2] * local.x + t[3] * local.y, local.z});
  if (!(out->wi.z > 0)) return false;  // rounded onto the horizon: the density vanishes there
  out->f = component_f(m, mix, c, out->wi);
  return height < disk_function_value(m.slices[mix.slice[c]].map, to_dir(out->wi), out->f);  // uses z only
}

// f_r(wo, wi) in RGB for a sample's weight and for eval(): one out-of-line copy, so that both
// round alike where f is ill-conditioned (grazing pairs, where inlined copies may differ).
[[gnu::noinline]] Rgb f_rgb(const Material::State& m, const Vec3& wi, const Dir& wo) { return m.brdf.eval_rgb(to_dir(wi), wo); }

// A sample at wi of density pdf, f its value there: the weight f · cos θi / pdf, or
// out_of_range where a value exceeds float range (parameters no library entry allows, e.g. a
// damaged file): reported, never returned as Inf or NaN.
BsdfSample weighted(const Vec3& wi, double pdf, const Rgb& f, int trials) {
  BsdfSample out;
  out.wi = wi;
  out.trials = static_cast<std::uint16_t>(trials);
  const double k = double(wi.z) / pdf;
  const Rgb weight{static_cast<float>(f.r * k), static_cast<float>(f.g * k), static_cast<float>(f.b * k)};
  if (!(pdf > 0) || !finite(static_cast<float>(pdf)) || !finite(f) || !finite(weight)) {
    out.status = SampleStatus::out_of_range;
    return out;
  }
  out.pdf = static_cast<float>(pdf);
  out.f = f;
  out.weight = weight;
  out.status = SampleStatus::ok;
  return out;
}

// Completes a sample from its accepted candidate of component c: pdf, f, weight. An accepted
// trial had f > 0, so only a value beyond float range can fail.
BsdfSample finish(const Material::State& m, const SliceMixture& mix, int component, const Candidate& cand,
                  const Dir& wo, int trials) {
  const double pdf = mix.count == 1 ? density_term(m, mix, 0, cand.f, cand.wi) : mixture_pdf(m, mix, cand.wi, component, cand.f);
  return weighted(cand.wi, pdf, f_rgb(m, cand.wi, wo), trials);
}

// SliceSampler::one_evaluation. Component c's view of the caller's direction wi: wi in the
// slice's frame and its disk point, taken to the kept side in a half slice. One out-of-line
// copy, so that a sample and pdf() find the same point for the same wi.
struct SlicePoint {
  Dir local;
  double x, y;
};
[[gnu::noinline]] SlicePoint slice_point(const Material::State& m, const SliceMixture& mix, int c, const Vec3& wi) {
  const double* t = mix.to_caller[c];
  SlicePoint p{{t[0] * double(wi.x) + t[2] * double(wi.y), t[1] * double(wi.x) + t[3] * double(wi.y), double(wi.z)}, 0, 0};
  direction_to_disk(m.slices[mix.slice[c]].map, p.local, &p.x, &p.y);
  const fb::SliceHalf half = m.one_evaluation_slices[mix.slice[c]].half;
  if (half == fb::SliceHalf::left) p.x = -std::fabs(p.x);
  if (half == fb::SliceHalf::lower) p.y = -std::fabs(p.y);
  return p;
}

bool in_rect(const fb::Leaf& leaf, const SlicePoint& p) {
  const double lx = fb::leaf_x0(leaf), ly = fb::leaf_y0(leaf);
  return p.x >= lx && p.x < lx + fb::leaf_width(leaf) && p.y >= ly && p.y < ly + fb::leaf_height(leaf);
}

// A leaf's density on the disk q in solid angle: times dA/dω = cos θi / j, j the disk function
// of f = 1 (the turns and the mirror keep cos θi).
[[gnu::noinline]] double solid_angle_density(DiskMap map, const SlicePoint& p, float q) {
  return double(q) * p.local.z / disk_function_value(map, p.local, 1.0);
}

// Component c's density at wi: that of the leaf whose rectangle holds wi's point, found by
// descending the stored nodes; 0 where no rectangle does.
double leaf_density(const Material::State& m, const SliceMixture& mix, int c, const Vec3& wi) {
  const SliceState& s = m.slices[mix.slice[c]];
  const detail::OneEvaluationSlice& oe = m.one_evaluation_slices[mix.slice[c]];
  const SlicePoint p = slice_point(m, mix, c, wi);
  std::uint32_t node = 0;
  double x0 = -1, y0 = -1, side = 2;
  for (;;) {  // child links only grow (verified at open): this ends
    const std::uint32_t link = oe.nodes[node].link();
    if (link == fb::kMirrorLink) return 0.0;  // a point on a half's axis
    if (link & fb::kLeafLinkBit) {
      const std::uint32_t k = link & ~fb::kLeafLinkBit;
      return in_rect(oe.stored_leaves[k], p) ? solid_angle_density(s.map, p, oe.stored_density[k]) : 0.0;
    }
    side *= 0.5;
    const std::uint32_t cx = p.x >= x0 + side, cy = p.y >= y0 + side;
    x0 += cx * side, y0 += cy * side;
    node = link + cx + 2 * cy;
  }
}

// The one-evaluation mixture density Σ w_s q_s at wi; component `known` (if any) takes
// known_density, which a sample found for the same wi without the descent.
[[gnu::noinline]] double one_evaluation_pdf(const Material::State& m, const SliceMixture& mix, const Vec3& wi, int known = -1,
                                            double known_density = 0) {
  double pdf = 0;
  for (int c = 0; c < mix.count; ++c) pdf += mix.weight[c] * (c == known ? known_density : leaf_density(m, mix, c, wi));
  return pdf;
}

// A point uniform in a leaf picked by the alias table, again while it falls off the disk (or its
// float direction rounds onto the horizon or out of every rectangle, where the density is 0):
// one f, for the weight. A "trial" is a point drawn. Where the float direction's point is still
// in the picked leaf's rectangle (all but a rounding's width at its edges), that leaf is the one
// pdf() would find: its density is taken without the descent.
template <class Next>
BsdfSample sample_one_evaluation(const Material::State& m, const SliceMixture& mix, int c, double u_leaf, double u_y,
                                 Next&& next, const Dir& wo) {
  const SliceState& s = m.slices[mix.slice[c]];
  const detail::OneEvaluationSlice& oe = m.one_evaluation_slices[mix.slice[c]];
  double a = u_leaf, b = u_y;
  for (int trial = 1; trial <= Material::kMaxTrials; ++trial) {
    double u_x, px, py;
    const fb::Leaf& leaf = detail::pick_leaf(s, a, &u_x);
    detail::trial_point(s, leaf, u_x, b, &px, &py);
    if (px * px + py * py < 1.0) {
      const Dir local = disk_to_direction(s.map, px, py);
      const double* t = mix.to_caller[c];
      const Vec3 wi = to_vec3({t[0] * local.x + t[1] * local.y, t[2] * local.x + t[3] * local.y, local.z});
      if (wi.z > 0) {
        const SlicePoint p = slice_point(m, mix, c, wi);
        const double own = in_rect(leaf, p) ? solid_angle_density(s.map, p, oe.sampled_density[&leaf - s.leaves])
                                            : leaf_density(m, mix, c, wi);
        const double pdf = one_evaluation_pdf(m, mix, wi, c, own);
        if (pdf > 0) return weighted(wi, pdf, f_rgb(m, wi, wo), trial);
      }
    }
    a = next(), b = next();
  }
  BsdfSample out;
  out.status = SampleStatus::too_many_trials;
  return out;
}

// Rejection loop inside component c's slice. The first trial's leaf and point uniforms are
// given and its height comes from `next`; every later trial draws its leaf, point and height
// from `next`, in that order. Returns the trial count, or 0 when it gave up.
// Each trial draws the next trial's leaf uniform before it evaluates f and starts fetching
// that leaf's alias slot: in an anisotropic material's megabytes of tables the slot is often a
// cache miss, which then overlaps this trial's f instead of starting the next trial. An
// accepted sample has drawn one uniform it did not use.
template <class Next>
int sample_component(const Material::State& m, const SliceMixture& mix, int c, double u_leaf, double u_y, Next&& next,
                     Candidate* out) {
  const SliceState& s = m.slices[mix.slice[c]];
  double a = u_leaf, b = u_y;
  for (int t = 1; t <= Material::kMaxTrials; ++t) {
    const double height = next();
    Dir local;
    const double bound = detail::propose(s, a, b, &local);
    a = next();
    detail::prefetch_pick(s, a);
    if (bound > 0 && accept(m, mix, c, local, height * bound, out)) return t;
    b = next();
  }
  return 0;
}

BsdfSample failure(SampleStatus status) {
  BsdfSample out;
  out.status = status;
  return out;
}

template <class Next>
BsdfSample sample_impl(const Material::State& m, const Vec3& wo_in, double u0, double u1, Next&& next) {
  if (!above_horizon(wo_in)) return failure(SampleStatus::below_horizon);
  // The slice choice depends on wo's direction only, not its length: it starts on the raw
  // input while the normalised wo (for f at the true wo) is computed alongside.
  const SliceMixture mix = mixture_for(m, to_dir(wo_in));
  const Dir wo = unit_incident(wo_in);
  if (mix.count == 0) return failure(SampleStatus::no_energy);
  double u_leaf;
  const int c = pick_component(mix, u0, &u_leaf);
  if (m.one_evaluation) return sample_one_evaluation(m, mix, c, u_leaf, u1, next, wo);
  Candidate cand;
  const int trials = sample_component(m, mix, c, u_leaf, u1, next, &cand);
  if (trials == 0) return failure(SampleStatus::too_many_trials);
  return finish(m, mix, c, cand, wo, trials);
}

}  // namespace

std::string_view Material::name() const noexcept { return state_->name; }
ModelId Material::model() const noexcept { return state_->brdf.id(); }
const BrdfModel& Material::brdf() const noexcept { return state_->brdf; }
std::uint64_t Material::content_hash() const noexcept { return state_->content_hash; }
std::size_t Material::slice_count() const noexcept { return state_->slices.size(); }
int Material::theta_slices() const noexcept { return state_->theta_slices; }
int Material::phi_slices() const noexcept { return state_->phi_slices; }
SliceChoice Material::slice_choice() const noexcept { return state_->blend_slices ? SliceChoice::blend : SliceChoice::nearest; }
SliceSampler Material::sampler() const noexcept { return state_->one_evaluation ? SliceSampler::one_evaluation : SliceSampler::rejection; }
const std::uint8_t* Material::section_data() const noexcept {
  return state_->section != nullptr ? state_->section : detail::reload_section(*state_);
}
std::size_t Material::section_size() const noexcept { return state_->section_size; }
SliceInfo Material::slice_info(std::size_t i) const noexcept { return state_->infos[i]; }

BsdfSample Material::sample(Vec3 wo, float u0, float u1) const noexcept {
  // A hash of everything the call depends on (the words of wo spread by odd multipliers, then
  // one SplitMix64 finaliser) gives the first trial's height, and a PCG32 seeded with it every
  // number after (the first trial already draws the second's leaf number, to prefetch).
  using detail::float_bits;
  const std::uint64_t key = (float_bits(u0) | (std::uint64_t(float_bits(u1)) << 32)) ^
                            (float_bits(wo.x) * 0x9e3779b97f4a7c15ull) ^ (float_bits(wo.y) * 0xc2b2ae3d27d4eb4full) ^
                            (float_bits(wo.z) * 0x165667b19e3779f9ull);
  struct HashedUniforms {
    std::uint64_t hash;
    detail::Pcg32 rest;
    bool first = true;
    double operator()() noexcept {
      if (first) {
        first = false;
        return double(hash >> 11) * 0x1p-53;
      }
      return rest.next_double();
    }
  };
  const std::uint64_t hash = detail::mix64(key);
  HashedUniforms next{hash, detail::Pcg32(hash)};
  return sample_impl(*state_, wo, u0, u1, next);
}

BsdfSample Material::sample(Vec3 wo, UniformSource uniform) const noexcept {
  auto next = [&uniform]() noexcept { return uniform.next(); };
  const double u0 = next(), u1 = next();
  return sample_impl(*state_, wo, u0, u1, next);
}

float Material::pdf(Vec3 wo, Vec3 wi) const noexcept {
  if (!above_horizon(wo) || !above_horizon(wi)) return 0.0f;
  const SliceMixture mix = mixture_for(*state_, to_dir(wo));
  return static_cast<float>(state_->one_evaluation ? one_evaluation_pdf(*state_, mix, wi) : mixture_pdf(*state_, mix, wi));
}

Rgb Material::eval(Vec3 wo, Vec3 wi) const noexcept {
  // wo normalised as sample() takes it: near the horizon opposite wo, wi + wo nearly cancels
  // and a float wo's length error of 2e-8 moved f by 2e-4 (Cook–Torrance at 89.2°), so that a
  // sample's weight and eval · cos / pdf disagreed.
  if (!above_horizon(wo) || !above_horizon(wi)) return {};
  return f_rgb(*state_, wi, unit_incident(wo));
}

// Batch (§3.6). Samples are first split over the mixture's slices (systematic sampling, so
// slice s gets w_s·N in expectation), then within a slice a stratified pass spends a fixed
// number T of trials split over the leaves in proportion to V_i (again systematically): each
// trial accepted with probability g/M_i gives an expected count T·∫_A g/ΣV in any region A,
// exactly ∝ g. T is chosen so that the pass rarely yields more than the slice's share; the
// shortfall is drawn with the independent sampler, and an excess (rare) is cut to a uniformly
// random subset (reservoir), which keeps every sample's distribution.
std::size_t Material::sample_batch(Vec3 wo_in, std::uint64_t seed, BsdfSample* out, std::size_t count) const noexcept {
  const State& m = *state_;
  if (count == 0) return 0;
  if (!above_horizon(wo_in)) return 0;
  const SliceMixture mix = mixture_for(m, to_dir(wo_in));
  const Dir wo = unit_incident(wo_in);
  if (mix.count == 0) return 0;
  detail::Pcg32 rng(detail::mix64(seed));

  std::size_t filled = 0;
  double cumulative = 0;
  const double offset = rng.next_double();
  for (int c = 0; c < mix.count; ++c) {
    const double before = cumulative;
    cumulative = c + 1 == mix.count ? 1.0 : cumulative + mix.weight[c];
    const auto share = static_cast<std::size_t>(std::floor(cumulative * count + offset)) -
                       static_cast<std::size_t>(std::floor(before * count + offset));
    if (share == 0) continue;
    const SliceState& s = m.slices[mix.slice[c]];
    BsdfSample* slot = out + filled;
    std::size_t made = 0, accepted = 0;

    auto next = [&rng]() noexcept { return rng.next_double(); };
    if (m.one_evaluation) {  // independent draws: no trials to stratify
      for (; made < share; ++made) slot[made] = sample_one_evaluation(m, mix, c, rng.next_double(), rng.next_double(), next, wo);
      filled += share;
      continue;
    }
    const double expected_rate = s.integral / s.envelope();  // acceptances per trial
    const double target = share - 4.0 * std::sqrt(double(share));
    // Not where a sample's mean trials exceed kMaxTrials (only a damaged file's integral does
    // that): the pass would spend target / rate trials (a flipped integral of 1e-300 made it
    // endless), where the independent sampler below gives up sample by sample.
    if (share >= 64 && target > 0 && expected_rate * Material::kMaxTrials >= 1) {
      const double trials = std::floor(target / expected_rate);
      const double stride = s.kept_envelope / trials;
      double next_at = rng.next_double() * stride, running = 0;
      for (std::uint32_t i = 0; i < s.leaf_count; ++i) {
        const fb::Leaf& leaf = s.leaves[i];
        running += fb::leaf_volume(leaf);
        for (; next_at < running; next_at += stride) {
          double px, py;
          const double u = rng.next_double(), v = rng.next_double();
          detail::trial_point(s, leaf, u, v, &px, &py);
          const double h = rng.next_double() * leaf.bound();
          if (px * px + py * py >= 1.0) continue;
          Candidate cand;
          if (!accept(m, mix, c, disk_to_direction(s.map, px, py), h, &cand)) continue;
          ++accepted;
          if (made < share) {
            slot[made++] = finish(m, mix, c, cand, wo, 1);
          } else {  // reservoir: keep a uniform subset of size `share`
            const auto r = static_cast<std::size_t>(rng.next_double() * double(accepted));
            if (r < share) slot[r] = finish(m, mix, c, cand, wo, 1);
          }
        }
      }
    }
    for (; made < share; ++made) {
      Candidate cand;
      const int trials = sample_component(m, mix, c, rng.next_double(), rng.next_double(), next, &cand);
      slot[made] = trials == 0 ? failure(SampleStatus::too_many_trials) : finish(m, mix, c, cand, wo, trials);
    }
    filled += share;
  }
  return filled;
}

}  // namespace brdfbake
