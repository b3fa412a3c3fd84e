// Poulin–Fournier 1990: a surface of parallel cylinders of radius 1 along the tangent t
// (rotated by tangent_deg from x), axes 2 + spacing apart and at height `height` above the
// floor between them (0: half-cylinders standing on the floor; −1: flat floor; towards 1:
// nearly whole cylinders). Every point of a cylinder or of the floor reflects with the
// normalised Phong lobe kd/π + ks (n+2)/(2π) max(0, reflect(wo, n_s)·wi)^n about its own
// normal n_s. The BRDF is the mean over one period P of the cross-section:
//   f = [∫_{lit ∩ seen} f_s (n_s·wi)(n_s·wo) ds] / (P ci co),
// counting only points both lit from wi and seen from wo, with blocking by the neighbouring
// cylinders; the floor gets the shadows the cylinders cast on it.
// In the cross-section (u across the cylinders, z up) a cylinder point is p(ψ) = (sin ψ,
// height + cos ψ) with normal (sin ψ, cos ψ). For a direction with cross-section angle ψ_w
// (tan ψ_w = w_u / w_z), the point is lit when δ = ψ − ψ_w ∈ (−π/2, π/2) and the ray misses
// the neighbour on the ψ_w side, i.e. sin δ < P cos ψ_w − 1 (for ψ_w > 0): one interval in ψ.
// The Lambert part of the arc integral is closed-form; each side of a lobe the arc leaves whole
// by half a 10-point Gauss–Hermite rule (it is near Gaussian and even about its peak); a side
// the arc cuts into by Gauss–Legendre on pieces split at its peak and at ±4 widths (8 points
// within), and beyond by a rule that follows its decay (Gauss–Laguerre in its decay length
// where it falls by more than e^16).
// Coefficients: [kd, ks, n, spacing, height, tangent (radians)].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include "brdfbake/models/elementary.h"
#include "brdfbake/models/gauss_legendre.h"
#include "brdfbake/vec.h"

namespace brdfbake::models {

struct PoulinFournier {
  static constexpr std::size_t kCoefficients = 6;
  // f is affine in these coefficients taken together (kd, ks): see Channels in models.h.
  static constexpr unsigned kLinearCoefficients = 0b11;
  // A lobe this many widths inside the arc and its support is whole (e^-18 beyond), and one
  // with n κ ≥ kHermiteExponent is Gaussian enough for 10 Gauss–Hermite points.
  static constexpr double kWholeLobe = 6, kHermiteExponent = 20;
  // A falling tail's steps stop when what is left of it is below this fraction of their sum.
  static constexpr double kTailRest = 1e-9;
  double kd = 0.5, ks = 0.5, n = 50, period = 2.5, height = 0, tangent = 0;
  double tx = 1, ty = 0, psi_max = kPi / 2, floor_half = 1, lobe_norm = 0;
  LobePower power;  // r^n
  int tail_exponent = 0;  // ⌊n⌋ up to kMaxWholeExponent: r^tail_exponent ≥ r^n for r ≤ 1

  bool load(const double* c) {
    kd = c[0], ks = c[1], n = c[2], period = 2 + c[3], height = c[4], tangent = c[5];
    tx = std::cos(tangent), ty = std::sin(tangent);
    psi_max = std::acos(std::clamp(-height, -1.0, 1.0));
    floor_half = std::sqrt(std::max(0.0, 1 - height * height));
    lobe_norm = ks * (n + 2) / (2 * kPi);
    power.set(n);
    tail_exponent = n >= 0 ? static_cast<int>(std::min(std::floor(n), double(kMaxWholeExponent))) : 0;
    return n >= 0 && c[3] >= 0 && height >= -1 && height < 1;
  }
  bool anisotropic() const { return height > -1; }
  bool mirror_y() const { return ty == 0; }  // cylinders along x: the mirror across them
  bool cross_section_axis(double* axis) const {  // the cylinders' (with any: height > −1)
    if (axis != nullptr) axis[0] = tx, axis[1] = ty;
    return anisotropic();
  }
  // Every cylinder normal is across the axis, so each point's lobe peaks where wi·t = −wo·t:
  // the highlight is a streak along h·t = 0, as thin as the lobe. Beyond kCrestExponent it is
  // thinner than the bake's grids (n 10⁶: probes 7 900× over a leaf bound at 81°). With 2·10⁴
  // here, a campaign with n in [2·10³, 3·10⁴] (48 probes a leaf) found n 2 022 with g 0.8 % over
  // a bound at normal incidence; 500 is about Ward::kCrestAlpha's width for a Phong lobe
  // (n ≈ 1/(2α²)): none of 100 with n in [500, 3·10⁴] over since (docs/accuracy.md).
  static constexpr double kCrestExponent = 500;
  bool crest_axis(double* axis) const { return ks > 0 && n > kCrestExponent && cross_section_axis(axis); }

  struct Interval {
    double lo, hi;
  };
  // Which expression gives each end of a lit interval, for section_regime() (f kinks where
  // one takes over from another).
  struct Ends {
    unsigned lo = 0, hi = 0;
  };
  // Cylinder points lit along a direction of cross-section angle psi_w (cos_w = cos psi_w).
  // Ends: 0 the terminator (ψ_w ± π/2), 1 the neighbour's shadow, 2 where the cylinder meets the floor.
  Interval arc_lit(double psi_w, double cos_w, Ends* ends = nullptr) const {
    const double reach = period * cos_w - 1;  // sin δ beyond this hits the neighbour
    const double limit = reach >= 1 ? kPi / 2 : std::asin(std::max(reach, -1.0));
    double lo = -kPi / 2, hi = kPi / 2;
    if (psi_w > 0) hi = std::min(hi, limit);
    if (psi_w < 0) lo = std::max(lo, -limit);
    if (ends != nullptr) {
      ends->lo = psi_w + lo < -psi_max ? 2 : psi_w < 0 && reach < 1 ? 1 : 0;
      ends->hi = psi_w + hi > psi_max ? 2 : psi_w > 0 && reach < 1 ? 1 : 0;
    }
    return {std::max(psi_w + lo, -psi_max), std::min(psi_w + hi, psi_max)};
  }
  // Floor points (u in [floor_half, P − floor_half]) outside the shadows of the cylinders at
  // 0 and P, for a direction with tan ψ_w = t. The shadow of a cylinder's above-floor part
  // is the range of u − z t over it; its ends are the tangent points if above the floor.
  // Ends: 0 the cylinder's foot, 1 its shadow (2, 3: the same for t < 0, mirrored).
  Interval floor_lit(double t, Ends* ends = nullptr) const {
    const double a = std::fabs(t), sec = std::sqrt(1 + a * a), sn = a / sec;
    const double right = height - sn >= 0 ? sec - height * a : floor_half;  // cylinder 0's shadow end
    const double left = height + sn >= 0 ? -sec - height * a : -floor_half;  // cylinder P's, minus P
    Interval r{std::max(floor_half, right), std::min(period - floor_half, period + left)};
    if (ends != nullptr) *ends = {right > floor_half ? 1u : 0u, left < -floor_half ? 1u : 0u};
    if (t < 0) {
      r = {period - r.hi, period - r.lo};
      if (ends != nullptr) *ends = {2 + ends->hi, 2 + ends->lo};
    }
    return r;
  }

  // What a wi of cross-section angle psi contributes with a given wo, whatever its angle along
  // the axis: the lit-and-seen arc [a, b] (empty when b ≤ a), cos(ψi − ψo), the Lambert part
  // of the arc integral per unit ri (the length of wi's cross-section component) and the lit
  // and seen floor span.
  struct Section {
    double psi = 0, a = 0, b = 0, cos_io = 0, lambert = 0, floor_seen = 0;
  };
  // What wo contributes by itself: its cross-section components, angle and length, the
  // cylinder arc and the floor span it sees, and its mirror direction (the geometry of one of
  // the two sides).
  // With `sectioned`, also the Section of one psi, which every wi evaluated with it must have
  // (a bake's albedo integrates along such lines; eval then skips that geometry).
  struct Incident {
    double u = 0, z = 0, psi = 0, r = 0;
    Interval arc{0, 0}, floor{0, 0};
    double cos_lo = 0, sin_lo = 0, cos_hi = 0, sin_hi = 0;  // of arc.lo and arc.hi (lit_and_seen's test)
    Dir mirror;
    bool sectioned = false;
    Section section;
  };
  Incident incident(const Dir& wo) const {
    Incident in;
    if (!(wo.z > 0)) return in;
    in.u = -wo.x * ty + wo.y * tx, in.z = wo.z;
    in.psi = std::atan2(in.u, wo.z);
    in.r = std::sqrt(in.u * in.u + wo.z * wo.z);
    in.arc = arc_lit(in.psi, wo.z / in.r);
    // The ends' cosines and sines without trigonometry: each end is the floor contact ±ψmax
    // (cos ψmax = −height), ψo ∓ asin(reach) at the neighbour's shadow or ψo ± π/2, as arc_lit chose.
    const double c = wo.z / in.r, s = in.u / in.r, reach = period * c - 1, rc = std::max(reach, -1.0);
    const double root = std::sqrt(std::max(0.0, (1 - rc) * (1 + rc)));  // cos asin(reach)
    const bool shadowed = reach < 1;
    if (in.arc.hi == psi_max) in.cos_hi = -height, in.sin_hi = floor_half;
    else if (in.psi > 0 && shadowed) in.cos_hi = c * root - s * rc, in.sin_hi = s * root + c * rc;
    else in.cos_hi = -s, in.sin_hi = c;
    if (in.arc.lo == -psi_max) in.cos_lo = -height, in.sin_lo = -floor_half;
    else if (in.psi < 0 && shadowed) in.cos_lo = c * root + s * rc, in.sin_lo = s * root - c * rc;
    else in.cos_lo = s, in.sin_lo = -c;
    in.floor = floor_lit(in.u / wo.z);
    in.mirror = reflect_about_normal(wo);
    return in;
  }
  // Which expression f follows along the line of wi with cross-section angle psi, as a code:
  // which expressions end the lit-and-seen arc and floor span eval integrates over (or that one
  // is empty). For this wo, f kinks along every psi where the code changes, and otherwise only
  // where a lobe's support meets an end (where the lobe is 0 to order n).
  unsigned section_regime(double psi, const Incident& o) const {
    Ends arc, floor;
    const Interval li = arc_lit(psi, std::cos(psi), &arc), fi = floor_lit(std::tan(psi), &floor);
    auto code = [](const Interval& lit, const Interval& seen, Ends ends) -> unsigned {
      if (!(std::min(lit.hi, seen.hi) > std::max(lit.lo, seen.lo))) return 0;
      const unsigned lo = seen.lo > lit.lo ? 4 : ends.lo, hi = seen.hi < lit.hi ? 4 : ends.hi;  // 4: wo's end
      return 1 + lo + 5 * hi;
    };
    return code(li, o.arc, arc) + 32 * code(fi, o.floor, floor);
  }
  // Where the lobe's centre ψ* = (ψ + ψo)/2 lies against the lit-and-seen arc, as a code, for
  // a lobe about as narrow as the bake's grids or narrower (n > kNarrowLobeExponent, width
  // ~1/√(4n) ≤ 0.9°; 0 otherwise): along the lines of wi's ψ where ψ* crosses an end of the
  // arc, f steps by much of the lobe within a few of its widths (n 10⁴, spacing 10, height 0.29
  // at 20°: ×3 within 0.06° of ψ = 88.5°), with no change of section_regime() there. The first
  // threshold, 3000, let a campaign find n 2 256 (RGB spacing 14–93, height −0.47) with g 4 %
  // over a leaf bound at 10°, where g falls 0.037 → 0.006 within 0.002 of the disk; at 1000 none
  // of 200 such random materials, 150 with n in [1000, 3000] and 150 in [400, 1000] (48 probes
  // a leaf) is over (docs/accuracy.md).
  static constexpr double kNarrowLobeExponent = 1000;
  unsigned section_lobe_regime(double psi, const Incident& o) const {
    if (!(ks > 0 && n > kNarrowLobeExponent)) return 0;
    const Interval li = arc_lit(psi, std::cos(psi));
    const double a = std::max(li.lo, o.arc.lo), b = std::min(li.hi, o.arc.hi), centre = 0.5 * (psi + o.psi);
    if (!(b > a)) return 0;
    return 1 + (centre < a ? 1u : 0u) + (centre > b ? 2u : 0u);
  }
  // The arc lit along a direction of cross-section angle psi and seen from wo's Incident o (psi's
  // cosine and sine times `length`, as section() takes them): arc_lit's interval cut by wo's arc.
  // The neighbour's shadow ends it at ψ ± asin(reach) on psi's side, but only where that edge
  // falls inside wo's arc: asin(reach) < E, E the gap from ψ to the end of wo's arc on that side,
  // is reach < sin E for |E| < π/2 (sin E and cos E from the ends' kept cosines and sines), holds
  // for any E ≥ π/2 and never for E ≤ −π/2. The arcsine, a seventh of an evaluation, is skipped
  // where it cannot matter.
  Interval lit_and_seen(double psi, double cos_psi, double sin_psi, double length, const Incident& o) const {
    Interval r{std::max(psi - kPi / 2, o.arc.lo), std::min(psi + kPi / 2, o.arc.hi)};
    const double reach = period * (cos_psi / length) - 1;  // arc_lit's, to the bit
    if (!(reach < 1) || psi == 0) return r;
    // For ψ < 0, mirrored: the gap from −ψ to −arc.lo.
    const bool up = psi > 0;
    const double end_cos = up ? o.cos_hi : o.cos_lo, end_sin = up ? o.sin_hi : -o.sin_lo, s = up ? sin_psi : -sin_psi;
    const double sin_gap = end_sin * cos_psi - end_cos * s, cos_gap = end_cos * cos_psi + end_sin * s;  // × length
    if (!(cos_gap > 0 ? reach * length < sin_gap : sin_gap > 0)) return r;
    const double limit = std::asin(std::max(reach, -1.0));
    if (up) r.hi = std::min(r.hi, psi + limit);
    else r.lo = std::max(r.lo, psi - limit);
    return r;
  }
  // The Section of cross-section angle psi for wo's Incident o, from psi's cosine and sine
  // times `length` (wi's cross-section components and their length ri, or 1).
  Section section(double psi, double cos_psi, double sin_psi, double length, const Incident& o) const {
    Section sc;
    sc.psi = psi;
    const Interval seen = lit_and_seen(psi, cos_psi, sin_psi, length, o);
    sc.a = seen.lo, sc.b = seen.hi;
    sc.cos_io = (cos_psi * o.z + sin_psi * o.u) / (length * o.r);  // from the projections
    if (sc.b > sc.a) {
      // ∫ (n·wi)(n·wo) dψ = ri ro/2 [(b − a) cos(ψi − ψo) + (sin(2b − ψi − ψo) − sin(2a − ψi − ψo))/2],
      // the sines' difference as cos(a + b − ψi − ψo) sin(b − a): two short series (absolute
      // error < 3e-14) where libm's two sines were 9 % of a bake.
      double m = sc.a + sc.b - psi - o.psi;  // within ±3π: reduced to ±π for the series
      constexpr double kRound = 0x1.8p52;  // adding it rounds to an integer (|m / 2π| < 2): nearbyint without the call
      m -= 2 * kPi * ((m * (0.5 * kInvPi) + kRound) - kRound);
      const double width = sc.b - sc.a;
      sc.lambert = kd * kInvPi * 0.5 * o.r * (width * sc.cos_io + cos_within_pi(m) * cos_within_pi(width - kPi / 2));
    }
    const Interval fi = floor_lit(sin_psi / cos_psi);
    sc.floor_seen = std::min(fi.hi, o.floor.hi) - std::max(fi.lo, o.floor.lo);
    return sc;
  }
  // o with the Section of psi, for evaluating wi of that cross-section angle only.
  Incident sectioned(const Incident& o, double psi) const {
    Incident in = o;
    in.sectioned = true;
    in.section = section(psi, std::cos(psi), std::sin(psi), 1.0, o);
    return in;
  }
  double eval(const Dir& wi, const Dir& wo) const { return eval(wi, wo, incident(wo)); }
  double eval(const Dir& wi, const Dir& wo, const Incident& o) const {
    const double ci = wi.z, co = wo.z;
    if (ci <= 0 || co <= 0) return 0.0;
    const double iu = -wi.x * ty + wi.y * tx;
    const double ri = std::sqrt(iu * iu + ci * ci), cosio = dot(wi, wo);
    const Section sc = o.sectioned ? o.section : section(std::atan2(iu, ci), ci, iu, ri, o);
    const bool arc = sc.b > sc.a;
    const double lambert = arc ? ri * sc.lambert : 0.0;
    double floor_part = 0;
    const double seen = sc.floor_seen;
    if (seen > 0) {
      const double r = dot(o.mirror, wi);
      const double floor_brdf = kd * kInvPi + (r > 0 ? lobe_norm * power(r) : 0.0);
      floor_part = seen * floor_brdf * ci * co;
    }
    // The arc's lobe is left out where all it could add is below 2^-60 of the rest, which it
    // would not move by more than an ulp: away from the streak r^n is that small along the whole
    // arc. In the paper shape's bake 21 % of the lobes have peak^n < 1e-12 (docs/performance.md).
    double lobe = 0;
    if (arc && lobe_norm > 0) {
      const double negligible = 0x1p-60 * (lambert + floor_part) / lobe_norm;
      lobe = lobe_norm * lobe_integral(sc.a, sc.b, sc.psi, o.psi, ri * o.r, ri * o.r * sc.cos_io, cosio, negligible);
    }
    return (lambert + lobe + floor_part) / (period * ci * co);
  }

 private:
  // ∫_a^b max(0, r(ψ)·wi)^n (n·wi)(n·wo) dψ, with r(ψ)·wi = A cos 2(ψ − ψ*) + B, where
  // A = ri ro and A cos(ψi − ψo) = a_cos_io (ri, ro: the lengths of the cross-section
  // components of wi and wo), B = A cos(ψi − ψo) − wi·wo.
  // Inlined into eval by request: left out of line (GCC 12 stops inlining it at this size) an
  // evaluation took 8 % more instructions and ~4 % more time (scratch loop over 1.9 M points).
  // Returns 0 when the integral is certainly at most `negligible`.
  [[gnu::always_inline]] inline double lobe_integral(double a, double b, double psi_i, double psi_o, double big_a, double a_cos_io, double cosio,
                                                     double negligible) const {
    // (n·wi)(n·wo) = (ri ro / 2)[cos(2ψ − ψi − ψo) + cos(ψi − ψo)], r = 2 (n·wi)(n·wo) − wi·wo.
    const double big_b = a_cos_io - cosio;
    const double peak = big_a + big_b;
    if (!(peak > 0)) return 0.0;
    // On the arc r ≤ peak ≤ 1 and (n·wi)(n·wo) = (r + wi·wo)/2 ≤ (peak + wi·wo)/2, so the integral
    // is at most peak^n (b − a)(peak + wi·wo)/2, and peak^n ≤ peak^⌊n⌋ (≤ 4096: squarings only).
    if (whole_power(peak, tail_exponent) * (b - a) * 0.5 * (peak + cosio) <= negligible) return 0.0;
    const double centre = 0.5 * (psi_i + psi_o);
    // Near the peak the lobe is ≈ exp(−(ψ − ψ*)² / (2 w²)), w² = peak / (4 n A).
    const double width = std::sqrt(peak / (4 * std::max(n, 1.0) * big_a));
    // Pieces in δ = ψ − ψ*: [−4w, 0] and [0, 4w] by 8 points, the tails beyond by decaying().
    // With n·wi = ri cos(ψ − ψi) and n·wo = ro cos(ψ − ψo), (n·wi)(n·wo) = (r + wi·wo)/2
    // and r = A cos 2δ + B: the integrand depends on cos 2δ alone (one cosine a node), and when
    // both inner pieces lie within [lo, hi] they are mirror images, evaluated once.
    // A rule's nodes go through each step together (the powers' squarings side by side). The
    // count is a constant of each call site (8, 6, 5, 3), so every loop below unrolls.
    auto nodes = [&](auto count_constant, const double* at, const double* weight, double scale) {
      constexpr int count = decltype(count_constant)::value;
      // Every node is within |2δ| ≤ π (inside the lobe's support) up to rounding, checked once
      // for the rule so that the cosines and powers run side by side without a branch.
      double r[8], lobe[8];
      bool within = true;
      for (int q = 0; q < count; ++q) within &= std::fabs(at[q]) <= 1.6;
      if (within)
        for (int q = 0; q < count; ++q) r[q] = big_a * cos_doubled_twice(2 * at[q]) + big_b;
      else
        for (int q = 0; q < count; ++q) r[q] = big_a * cos_within_pi(2 * at[q]) + big_b;
      for (int q = 0; q < count; ++q) lobe[q] = std::max(r[q], 0.0);
      power.apply(lobe, count);
      double part = 0;
      for (int q = 0; q < count; ++q) part += (r[q] > 0 ? weight[q] : 0.0) * lobe[q] * (r[q] + cosio);
      return 0.5 * scale * part;
    };
    auto legendre = [&](double from, double to) {
      if (!(to > from)) return 0.0;
      const double mid = 0.5 * (from + to), rad = 0.5 * (to - from);
      double at[8];
      for (int q = 0; q < 8; ++q) at[q] = mid + rad * kGauss8Nodes[q];
      return nodes(std::integral_constant<int, 8>{}, at, kGauss8Weights, rad);
    };
    // ∫ from δ = start outwards (direction ±1) to infinity of an integrand falling like
    // e^{−|δ − start|/decay}: Gauss–Laguerre in units of the decay length. Beyond a whole
    // inner piece (start = ±4w) the tail is ~e^-8 of the peak and ~3e-5 of the lobe, and near
    // Gaussian: e^{−s − s²/32} in decay lengths s, which 3 points integrate within 6e-5 (6 points:
    // 5e-8), 2e-9 of the lobe. Where the arc cuts into the lobe the tail is all of it: 6 points.
    auto laguerre = [&](double start, double direction, double decay, bool after_core) {
      double at[6];
      const int count = after_core ? 3 : 6;
      const double* node = after_core ? kLaguerre3Nodes : kLaguerre6Nodes;
      for (int q = 0; q < count; ++q) at[q] = start + direction * decay * node[q];
      return after_core ? nodes(std::integral_constant<int, 3>{}, at, kLaguerre3ScaledWeights, decay)
                        : nodes(std::integral_constant<int, 6>{}, at, kLaguerre6ScaledWeights, decay);
    };
    auto integrand_at = [&](double d) {
      const double r = big_a * cos_within_pi(2 * d) + big_b;
      return r > 0 ? power(r) * 0.5 * (r + cosio) : 0.0;
    };
    // r^n falls away from the peak with decay length r / (n |dr/dδ|), |dr/dδ| = 2A |sin 2δ|
    // (infinite where r^n is flat; unused where r ≤ 0, beyond the lobe's support).
    auto decay_at = [&](double d) {
      const double c = cos_within_pi(2 * d), r = big_a * c + big_b;
      const double slope = 2 * big_a * std::sqrt(std::max(0.0, 1 - c * c)) * std::max(n, 0.0);
      return r > 0 && slope > 0 ? r / slope : HUGE_VAL;
    };
    // ∫ between `near` (the end nearer the peak) and `far` of the falling lobe. Where it falls
    // by less than e^8 over the piece, Gauss–Legendre on it; where by more than e^16,
    // Gauss–Laguerre from `near` (its nodes reach 16 decay lengths, inside the piece; what lies
    // beyond `far` is below e^-16 of the start, and falling); in between, Gauss–Legendre steps
    // of 8 decay lengths (each at least halves what is left) until one of those holds, or what
    // is left is below kTailRest of what they summed. Not a Laguerre sum from `far` subtracted:
    // beyond `far`, r^n need not keep falling (r is periodic in δ, lowest at δ = ±π/2). (A
    // 4-point rule once took such pieces: f 8.95e-5 where the definition gives 2.109e-4, for an
    // arc that excludes the peak.)
    auto decaying = [&](double near, double far, bool after_core) {
      const double direction = far > near ? 1.0 : -1.0;
      double part = 0;
      for (;; after_core = false) {
        const double length = std::fabs(far - near), decay = decay_at(near);
        if (!(length > 8 * decay)) return part + (direction > 0 ? legendre(near, far) : legendre(far, near));
        if (length >= 16 * decay) return part + laguerre(near, direction, decay, after_core);
        const double step = near + direction * 8 * decay;
        part += direction > 0 ? legendre(near, step) : legendre(step, near);
        near = step;
        // Towards the support's end r^n falls like a power of the distance to it, not
        // exponentially: the decay length shrinks with that distance, so for n between 8 and 16
        // neither test above ever holds and the steps would go on to the last bits of a double
        // (3.5 µs an evaluation at n 10). From `near` to `far` (one side of the peak, inside the
        // support) the integrand falls, so what is left is below its value at `near` times
        // the length.
        if (integrand_at(near) * std::fabs(far - near) <= kTailRest * part) return part;
      }
    };
    // The lobe's support, r > 0, is |δ| < half with cos 2·half = −B/A; whether it reaches
    // kWholeLobe widths is asked of that cosine (no arccosine for the common whole lobe).
    // Where it does and the lobe is Gaussian enough (n κ ≥ kHermiteExponent), each side of the
    // peak the arc leaves whole is half a Gauss–Hermite sum over δ = √2 w t: the integrand is
    // even in δ, so 5 cosines for 10 points (against 8 + 3 for that side's pieces). In t the
    // lobe is e^{−t²} times ≈ e^{−t⁴/(2 n κ)}, κ = A / (A + B) (n κ is the exponent seen near the
    // peak); for cosⁿ 2δ the rule is within 3.3e-8 of the integral at n 20, 3.9e-10 at 50, and
    // over 10 parameter sets f moved at most 5.3e-8 from the pieces' value.
    const double whole = 2 * kWholeLobe * width, w4 = 4 * width;
    const bool gaussian = whole <= kPi && -big_b <= big_a * cos_within_pi(whole) && n * big_a >= kHermiteExponent * peak;
    // With the peak inside the arc, each side is then one of: whole (the arc reaches kWholeLobe
    // widths), the half sum; cut beyond the inner piece (4 to 6 widths), the half sum less the
    // tail beyond the cut, by the 3-point Laguerre rule of a tail after the core (what the
    // pieces below take there too, within 2e-9 of the lobe); cut within it, the piece alone.
    // A shadow's edge near the highlight cuts one side (counted over the paper shape's bake:
    // 9 % of its evaluations within 4 widths, 6 % at 4–6); the half sum serves both sides.
    const double left = centre - a, right = b - centre;  // how far the arc reaches either side
    if (gaussian && left >= 0 && right >= 0 && std::max(left, right) >= w4) {
      double at[5];
      for (int q = 0; q < 5; ++q) at[q] = std::sqrt(2.0) * width * kHermite10Nodes[q];
      const double half_sum = nodes(std::integral_constant<int, 5>{}, at, kHermite10ScaledWeights, std::sqrt(2.0) * width);  // one whole side
      auto side = [&](double reach) {  // the integrand is even in δ: either side as δ ∈ [0, reach]
        if (reach >= kWholeLobe * width) return half_sum;
        if (reach >= w4) return half_sum - laguerre(reach, 1.0, decay_at(reach), true);
        return legendre(0, reach);
      };
      return side(left) + side(right);
    }
    const double support = std::clamp(-big_b / big_a, -1.0, 1.0);  // half = acos(support) / 2
    const double half = 0.5 * std::acos(support);
    const double lo = std::max(a, centre - half), hi = std::min(b, centre + half);
    if (!(hi > lo)) return 0.0;
    const double dlo = lo - centre, dhi = hi - centre;
    auto clip = [&](double d) { return std::clamp(d, dlo, dhi); };
    double sum = decaying(clip(-w4), dlo, dlo <= -w4) + decaying(clip(w4), dhi, dhi >= w4);
    if (dlo <= -w4 && dhi >= w4) sum += 2 * legendre(0, w4);
    else sum += legendre(clip(-w4), clip(0)) + legendre(clip(0), clip(w4));
    return sum;
  }
};

}  // namespace brdfbake::models
