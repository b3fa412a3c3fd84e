// What only the bake asks of a model, beyond f itself (runtime/include/brdfbake/models.h):
// where its crests lie, how to bound it along the horizon, the axis of a surface of parallel
// cylinders and where f kinks about it. A model opts in by declaring the hook on its struct
// (models/*.h); these traits detect the hooks, combine them over a material's channels and
// dispatch them on a BrdfModel. The runtime never needs them.
#pragma once

#include <type_traits>
#include <utility>

#include "brdfbake/models.h"

namespace brdfbake::compiler {

// Models of a surface of parallel grooves or cylinders declare cross_section_axis(): f depends
// on wi through its angle about that axis in the surface (Poulin–Fournier: its shadows kink f
// along the great circles through the axis), and the bake integrates its albedo about it. Such
// a surface is its own mirror image across the cross-section plane: f is unchanged when both
// directions are reflected across it.
template <class M, class = void>
struct HasCrossSectionAxis : std::false_type {};
template <class M>
struct HasCrossSectionAxis<M, std::void_t<decltype(std::declval<const M&>().cross_section_axis(nullptr))>> : std::true_type {};

// Models whose lobe can be a crest thinner than any grid declare crest_axis(axis): true, with
// the unit vector a in the surface plane, when the crest is the half vectors with h·a = 0
// (Schlick's anisotropy and Ward with αx ≪ αy: a = x; Poulin–Fournier's streak: a = the
// cylinders' axis). The bake's bounds look for it where (wi + wo)·a changes sign, and albedos
// are integrated over h (or about the cylinders' axis).
template <class M, class = void>
struct HasCrest : std::false_type {};
template <class M>
struct HasCrest<M, std::void_t<decltype(std::declval<const M&>().crest_axis(nullptr))>> : std::true_type {};

// Models whose lobe can be confined to a band along the horizon thinner than any grid declare
// hugs_horizon() (whether it can, for these coefficients) and horizon_sup(wo, φ0, φ1, z0, z1,
// times_cos): an upper bound of f, or of f cos θi, over the wi of azimuth in [φ0, φ1] and cos θ
// in [z0, z1]. The bake bounds the cells along the disk's rim with it (Lafortune lobes with
// cz < 0; Strauss, whose Fresnel and shadowing terms make a peak within a degree of the horizon).
template <class M, class = void>
struct HasHorizonBand : std::false_type {};
template <class M>
struct HasHorizonBand<M, std::void_t<decltype(std::declval<const M&>().horizon_sup(Dir{}, 0.0, 0.0, 0.0, 0.0, true))>>
    : std::true_type {};

// The crests of a material: up to one axis a channel (crest_axes), and a function of (wi, wo)
// whose zero set is all of them: wi + wo = 2 (h·wi) h, so (wi + wo)·a has the sign of h·a, and
// the product over the axes changes sign wherever one factor does.
inline constexpr int kMaxCrestAxes = 3;
inline double crest_side(const double (*axes)[2], int count, const Dir& wi, const Dir& wo) {
  double r = 1.0;
  for (int j = 0; j < count; ++j) r *= (wi.x + wo.x) * axes[j][0] + (wi.y + wo.y) * axes[j][1];
  return r;
}

namespace detail {

template <class C>
inline constexpr bool kMeasured = std::is_same_v<std::decay_t<C>, models::MerlChannels>;

// The scalar model type M of channels C = models::Channels<M>.
template <class C>
using ScalarOf = std::decay_t<decltype(std::declval<const C&>().grey)>;

// The distinct crest axes of every channel, into axes[0, kMaxCrestAxes), and how many.
template <class C>
int crest_axes(const C& c, double (*axes)[2]) {
  int found = 0;
  if constexpr (!kMeasured<C>) {
    if constexpr (HasCrest<ScalarOf<C>>::value) {
      for (int k = 0; k < c.count; ++k) {
        double a[2];
        if (!c.channel[k].crest_axis(a)) continue;
        bool known = false;
        for (int j = 0; j < found; ++j) known = known || (axes[j][0] == a[0] && axes[j][1] == a[1]);
        if (!known) axes[found][0] = a[0], axes[found][1] = a[1], ++found;
      }
    }
  }
  return found;
}

template <class C>
bool hugs_horizon(const C& c) {
  if constexpr (!kMeasured<C>) {
    if constexpr (HasHorizonBand<ScalarOf<C>>::value) {
      for (int k = 0; k < c.count; ++k)
        if (c.channel[k].hugs_horizon()) return true;
    }
  }
  return false;
}

// The luminance's bound from the channels' (its weights are positive).
template <class C>
double horizon_sup(const C& c, const Dir& wo, double phi0, double phi1, double z0, double z1, bool times_cos) {
  if constexpr (!kMeasured<C>) {
    if constexpr (HasHorizonBand<ScalarOf<C>>::value) {
      auto sup = [&](const auto& m) { return m.horizon_sup(wo, phi0, phi1, z0, z1, times_cos); };
      if (c.count == 1) return sup(c.channel[0]);
      if (c.single_luminance) return sup(c.grey);
      return brdfbake::luminance(sup(c.channel[0]), sup(c.channel[1]), sup(c.channel[2]));
    }
  }
  return 0.0;
}

// The channels' common axis (x, y in the surface), when every channel has the same one.
template <class C>
bool cross_section_axis(const C& c, double* axis) {
  if constexpr (!kMeasured<C>) {
    if constexpr (HasCrossSectionAxis<ScalarOf<C>>::value) {
      double first[2], other[2];
      if (!c.channel[0].cross_section_axis(first)) return false;
      for (int k = 1; k < c.count; ++k)
        if (!c.channel[k].cross_section_axis(other) || other[0] != first[0] || other[1] != first[1]) return false;
      if (axis != nullptr) axis[0] = first[0], axis[1] = first[1];
      return true;
    }
  }
  return false;
}

// code(scalar model, its incident) of every channel, mixed into one that changes where any does.
template <class C, class Code>
unsigned mixed_code(const C& c, const typename C::Incident& in, Code&& code) {
  unsigned mixed = 0;
  for (int k = 0; k < c.count; ++k) mixed = mixed * 0x9E3779B1u ^ code(c.channel[k], in.channel[k]);
  return mixed;
}

// code(channels, their Incident) for a cross-section model `in` was made for; 0 otherwise.
template <class Code>
unsigned incident_code(const BrdfModel& brdf, const BrdfModel::Incident& in, Code&& code) {
  return brdf.visit([&](const auto& c) -> unsigned {
    using C = std::decay_t<decltype(c)>;
    if constexpr (!kMeasured<C>) {
      if constexpr (C::kHasIncident && HasCrossSectionAxis<ScalarOf<C>>::value) {
        if (const auto* data = in.data<typename C::Incident>()) return mixed_code(c, *data, code);
      }
    }
    return 0;
  });
}

}  // namespace detail

// Measured data: f is piecewise constant over its bins (bounds and quadrature treat it so).
inline bool piecewise_constant(const BrdfModel& brdf) { return brdf.id() == ModelId::merl; }
// The table of a measured material (whose bins bound the bake's cells), else nullptr.
inline const models::Merl* measured_table(const BrdfModel& brdf) {
  return brdf.visit([](const auto& c) -> const models::Merl* {
    if constexpr (detail::kMeasured<decltype(c)>) {
      return &c.table;
    } else {
      return nullptr;
    }
  });
}
// f kinks along the ring cos θi = cos θo (Ashikhmin–Shirley divides by max(cos θi, cos θo)),
// where a tent's top can lie between any grid's vertices.
inline bool kinks_at_equal_elevation(const BrdfModel& brdf) { return brdf.id() == ModelId::ashikhmin_shirley; }

// The axes of f's crests narrower than any grid (HasCrest; crest_side gives the function whose
// zero set they are), into axes[0, kMaxCrestAxes), and how many.
inline int crest_axes(const BrdfModel& brdf, double (*axes)[2]) {
  return brdf.visit([&](const auto& c) { return detail::crest_axes(c, axes); });
}
inline bool has_crest(const BrdfModel& brdf) {
  double axes[kMaxCrestAxes][2];
  return crest_axes(brdf, axes) > 0;
}

// Whether a lobe can hug the horizon more tightly than any grid, and then an upper bound of the
// luminance f (times cos θi if times_cos) over the wi of azimuth in [phi0, phi1] and cos θ in
// [z0, z1].
inline bool hugs_horizon(const BrdfModel& brdf) {
  return brdf.visit([](const auto& c) { return detail::hugs_horizon(c); });
}
inline double horizon_sup(const BrdfModel& brdf, const Dir& wo, double phi0, double phi1, double z0, double z1,
                          bool times_cos) {
  return brdf.visit([&](const auto& c) { return detail::horizon_sup(c, wo, phi0, phi1, z0, z1, times_cos); });
}

// Whether f depends on wi through its angle about an axis in the surface (parallel cylinders);
// if so, the axis as (x, y) in `axis` (may be null).
inline bool cross_section_axis(const BrdfModel& brdf, double* axis) {
  return brdf.visit([&](const auto& c) { return detail::cross_section_axis(c, axis); });
}
// With a cross-section axis: a code for the expression f(·, in.wo()) follows along the line of
// wi at angle psi about the axis; where it changes, f kinks along that line.
inline unsigned cross_section_regime(const BrdfModel& brdf, double psi, const BrdfModel::Incident& in) {
  return detail::incident_code(brdf, in, [psi](const auto& m, const auto& data) { return m.section_regime(psi, data); });
}
// The same for where a lobe narrower than any grid steps as its centre crosses an end of the
// lit and seen cylinder arc (constant 0 for broader lobes): f steps along those lines of ψ.
inline unsigned cross_section_lobe_regime(const BrdfModel& brdf, double psi, const BrdfModel::Incident& in) {
  return detail::incident_code(brdf, in, [psi](const auto& m, const auto& data) { return m.section_lobe_regime(psi, data); });
}
// `in` for wi at angle psi about the axis only (what f takes from psi, computed once): the same
// values as `in` for those wi, to rounding. Without an axis, `in` itself.
inline BrdfModel::Incident cross_section_incident(const BrdfModel& brdf, const BrdfModel::Incident& in, double psi) {
  return brdf.visit([&](const auto& c) -> BrdfModel::Incident {
    using C = std::decay_t<decltype(c)>;
    if constexpr (!detail::kMeasured<C>) {
      if constexpr (C::kHasIncident && HasCrossSectionAxis<detail::ScalarOf<C>>::value) {
        if (const auto* data = in.data<typename C::Incident>()) {
          typename C::Incident out = *data;
          for (int k = 0; k < c.count; ++k) out.channel[k] = c.channel[k].sectioned(data->channel[k], psi);
          if (c.single_luminance) out.grey = c.grey.sectioned(data->grey, psi);
          return in.with_data(out);
        }
      }
    }
    return in;
  });
}

}  // namespace brdfbake::compiler
