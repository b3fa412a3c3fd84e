// The BRDF models brdfbake can bake, behind one value type. Header-only: the compiler builds
// the quadtrees from these evaluators and the runtime evaluates the same code while sampling.
// Adding a model: a header in models/ (a struct with kCoefficients, load() and eval()), an
// enum value in model_id.h and in schema/baked_library.fbs (a static_assert in the runtime
// ties the two), a member and a case in BrdfModel::visit_member, and its parameter table in
// compiler/src/library/model_parameters.cpp. A model that computes part of f from wo alone may
// also declare an Incident (see HasIncident), listed in BrdfModel::Incident. What only the bake
// asks of a model (crests, horizon bounds, cross sections) is in compiler/src/model/bake_model.h.
//
// Colour: a model's coefficients are one block per channel, one block (grey) or three (RGB),
// each evaluated by the same scalar code; the sampler follows the luminance of f.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cmath>
#include <type_traits>
#include <utility>
#include <variant>

#include "brdfbake/models/ashikhmin_shirley.h"
#include "brdfbake/models/beard_maxwell.h"
#include "brdfbake/models/blinn.h"
#include "brdfbake/models/cook_torrance.h"
#include "brdfbake/models/coupled.h"
#include "brdfbake/models/htsg.h"
#include "brdfbake/models/lafortune.h"
#include "brdfbake/models/lambert.h"
#include "brdfbake/models/lewis.h"
#include "brdfbake/models/merl.h"
#include "brdfbake/models/minnaert.h"
#include "brdfbake/models/oren_nayar.h"
#include "brdfbake/models/phong.h"
#include "brdfbake/models/poulin_fournier.h"
#include "brdfbake/models/schlick.h"
#include "brdfbake/models/strauss.h"
#include "brdfbake/models/ward.h"
#include "brdfbake/model_id.h"
#include "brdfbake/vec.h"

namespace brdfbake {

namespace models {

// Anisotropic models unchanged by the mirror y → −y of both directions declare mirror_y()
// (isotropic ones are, as they depend on azimuths only through cos(φi − φo)).
template <class M, class = void>
struct HasMirrorY : std::false_type {};
template <class M>
struct HasMirrorY<M, std::void_t<decltype(std::declval<const M&>().mirror_y())>> : std::true_type {};

// Models whose f can depend on the azimuth of wo declare anisotropic(); the others cannot.
template <class M, class = void>
struct HasAnisotropic : std::false_type {};
template <class M>
struct HasAnisotropic<M, std::void_t<decltype(std::declval<const M&>().anisotropic())>> : std::true_type {};

// Models that compute part of f from wo alone declare a struct Incident, incident(wo) and
// eval(wi, wo, incident): callers evaluating many wi against one wo (a bake's slice) compute it once.
template <class M, class = void>
struct HasIncident : std::false_type {};
template <class M>
struct HasIncident<M, std::void_t<typename M::Incident>> : std::true_type {};
struct NoIncident {};
template <class M, bool = HasIncident<M>::value>
struct IncidentOf {
  using type = NoIncident;
};
template <class M>
struct IncidentOf<M, true> {
  using type = typename M::Incident;
};
template <class M>
double eval_at(const M& m, const Dir& wi, const Dir& wo, const typename IncidentOf<M>::type& in) {
  if constexpr (HasIncident<M>::value) {
    return m.eval(wi, wo, in);
  } else {
    return m.eval(wi, wo);
  }
}

// Models that are affine in some coefficients taken together declare kLinearCoefficients, a
// bit mask of their indices in the block (see Channels); only the first 32 can be.
template <class M, class = void>
struct HasLinearCoefficients : std::false_type {};
template <class M>
struct HasLinearCoefficients<M, std::void_t<decltype(M::kLinearCoefficients)>> : std::true_type {};

// One scalar model per channel: grey materials evaluate once, RGB ones three times, except
// for the luminance of an RGB material whose channels differ only in coefficients f is affine
// in: since the luminance weights sum to 1, luminance(f) is then f at the luminance of those
// coefficients, one evaluation (the sampler's function, in every trial).
template <class M>
struct Channels {
  M channel[3];
  M grey;                   // the luminance model, when `single_luminance`
  int count = 1;
  bool single_luminance = false;

  bool load(const double* c, std::size_t n) {
    std::size_t block = 0;
    if constexpr (std::is_same_v<M, Lafortune>) {
      block = Lafortune::block_size(c, n);
    } else {
      block = M::kCoefficients;
    }
    if (block == 0 || n % block != 0 || (n / block != 1 && n / block != 3)) return false;
    count = static_cast<int>(n / block);
    for (int k = 0; k < count; ++k)
      if (!channel[k].load(c + k * block)) return false;
    single_luminance = false;
    if constexpr (HasLinearCoefficients<M>::value) {
      if (count == 3) single_luminance = load_grey(c);
    }
    return true;
  }
  double luminance(const Dir& wi, const Dir& wo) const {
    if (count == 1) return channel[0].eval(wi, wo);
    if (single_luminance) return grey.eval(wi, wo);
    return brdfbake::luminance(channel[0].eval(wi, wo), channel[1].eval(wi, wo), channel[2].eval(wi, wo));
  }
  // The channels' values of wo alone, and the luminance from them (the same value as above).
  static constexpr bool kHasIncident = HasIncident<M>::value;
  struct Incident {
    typename IncidentOf<M>::type channel[3], grey;
  };
  Incident incident(const Dir& wo) const {
    Incident in{};
    if constexpr (kHasIncident) {
      for (int k = 0; k < count; ++k) in.channel[k] = channel[k].incident(wo);
      if (single_luminance) in.grey = grey.incident(wo);
    }
    return in;
  }
  double luminance(const Dir& wi, const Dir& wo, const Incident& in) const {
    if (count == 1) return eval_at(channel[0], wi, wo, in.channel[0]);
    if (single_luminance) return eval_at(grey, wi, wo, in.grey);
    return brdfbake::luminance(eval_at(channel[0], wi, wo, in.channel[0]), eval_at(channel[1], wi, wo, in.channel[1]),
                               eval_at(channel[2], wi, wo, in.channel[2]));
  }
  Rgb rgb(const Dir& wi, const Dir& wo) const {
    if (count == 1) {
      const float v = static_cast<float>(channel[0].eval(wi, wo));
      return {v, v, v};
    }
    return {static_cast<float>(channel[0].eval(wi, wo)), static_cast<float>(channel[1].eval(wi, wo)),
            static_cast<float>(channel[2].eval(wi, wo))};
  }
  // The luminance model from three blocks, if they agree outside M::kLinearCoefficients.
  bool load_grey(const double* c) {
    constexpr std::size_t block = M::kCoefficients;
    double mixed[block];
    for (std::size_t i = 0; i < block; ++i) {
      const double r = c[i], g = c[block + i], b = c[2 * block + i];
      if (i < 32 && (M::kLinearCoefficients >> i & 1u)) {  // (a shift by 32 or more is undefined: coupled has 37)
        mixed[i] = brdfbake::luminance(r, g, b);
      } else if (r == g && g == b) {
        mixed[i] = r;
      } else {
        return false;
      }
    }
    return grey.load(mixed);
  }
  bool anisotropic() const {
    if constexpr (HasAnisotropic<M>::value) {
      for (int k = 0; k < count; ++k)
        if (channel[k].anisotropic()) return true;
    }
    return false;
  }
  bool mirror_y() const {
    if constexpr (HasMirrorY<M>::value) {
      for (int k = 0; k < count; ++k)
        if (!channel[k].mirror_y()) return false;
      return true;
    } else {
      return !anisotropic();
    }
  }
};

// The measured table is RGB by itself.
struct MerlChannels {
  Merl table;
  static constexpr bool kHasIncident = false;
  double luminance(const Dir& wi, const Dir& wo) const { return table.eval(wi, wo); }
  Rgb rgb(const Dir& wi, const Dir& wo) const { return table.eval_rgb(wi, wo); }
  bool anisotropic() const { return false; }
  bool mirror_y() const { return false; }  // a measured table's noise is not symmetric
};

}  // namespace models

// One material's BRDF: a model id and its coefficients. Small, copyable, no allocation; merl
// and lafortune borrow their tables (the baked file's, or the compiler's).
class BrdfModel {
 private:
  // Calls fn with the member of the model named by id_ (const or not, as self is).
  template <class Self, class Fn>
  static decltype(auto) visit_member(Self& self, Fn&& fn) {
    switch (self.id_) {
      case ModelId::lambert: return fn(self.lambert_);
      case ModelId::lewis: return fn(self.lewis_);
      case ModelId::blinn: return fn(self.blinn_);
      case ModelId::ward: return fn(self.ward_);
      case ModelId::cook_torrance: return fn(self.cook_torrance_);
      case ModelId::merl: return fn(self.merl_);
      case ModelId::ashikhmin_shirley: return fn(self.ashikhmin_shirley_);
      case ModelId::beard_maxwell: return fn(self.beard_maxwell_);
      case ModelId::coupled: return fn(self.coupled_);
      case ModelId::htsg: return fn(self.htsg_);
      case ModelId::lafortune: return fn(self.lafortune_);
      case ModelId::minnaert: return fn(self.minnaert_);
      case ModelId::oren_nayar: return fn(self.oren_nayar_);
      case ModelId::phong: return fn(self.phong_);
      case ModelId::poulin_fournier: return fn(self.poulin_fournier_);
      case ModelId::schlick_single: return fn(self.schlick_single_);
      case ModelId::schlick_double: return fn(self.schlick_double_);
      case ModelId::strauss: return fn(self.strauss_);
    }
    return fn(self.lambert_);
  }

 public:
  BrdfModel() = default;

  // Calls fn with this material's channels: a models::Channels<M> for the model M it names, or
  // models::MerlChannels. How a tool asks a model for what BrdfModel does not forward.
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const {
    return visit_member(*this, std::forward<Fn>(fn));
  }

  // Builds the model from the coefficient vector stored in a baked file (layout documented in
  // each models/*.h). Returns false when the count or a value does not fit the model.
  static bool from_coefficients(ModelId id, const double* c, std::size_t n, const float* measured_rgb, BrdfModel* out);
  // The same with the measured table as models::Merl holds it (float or half precision).
  static bool from_coefficients(ModelId id, const double* c, std::size_t n, const models::Merl& measured, BrdfModel* out);

  ModelId id() const { return id_; }
  // True when f(wi, wo) depends on the azimuth of wo, not only on the angle between azimuths.
  bool anisotropic() const {
    return visit_member(*this, [](const auto& m) { return m.anisotropic(); });
  }
  // True when f is unchanged by the mirror y → −y of both directions: every analytic isotropic
  // model, and the anisotropic ones whose tangent is the x axis. Measured tables are not assumed to be.
  // Every such model here is unchanged by a half turn too, hence also by the mirror x → −x.
  bool mirror_symmetric() const {
    return visit_member(*this, [](const auto& m) { return m.mirror_y(); });
  }
  // Whether incident() keeps anything beyond wo itself (HTSG, Oren–Nayar, Poulin–Fournier):
  // only then is an Incident worth its bytes to a caller that evaluates many wi against one wo.
  bool has_incident() const {
    return visit_member(*this, [](const auto& m) { return std::decay_t<decltype(m)>::kHasIncident; });
  }
  // f_r(wi, wo) (RGB) and its luminance, the function the sampler follows. Zero below the horizon.
  Rgb eval_rgb(const Dir& wi, const Dir& wo) const {
    return visit_member(*this, [&](const auto& m) { return m.rgb(wi, wo); });
  }
  double eval_luminance(const Dir& wi, const Dir& wo) const {
    return visit_member(*this, [&](const auto& m) { return m.luminance(wi, wo); });
  }

  // f_r(·, wo) for one fixed wo: what the model computes from wo alone, computed once
  // (HTSG's shadowing of wo, Oren–Nayar's θo, Poulin–Fournier's arcs seen from wo). For callers that evaluate
  // many wi against one wo, as a bake does ~10⁵ times a slice. Same values as eval_luminance;
  // an Incident is only meaningful for the model that made it.
  class Incident {
   public:
    const Dir& wo() const { return wo_; }
    // The model's own part, of type C::Incident for the channels C that made it, or nullptr.
    template <class T>
    const T* data() const {
      return std::get_if<T>(&data_);
    }
    // The same Incident with its model's part replaced (by data of the type data() returned).
    template <class T>
    Incident with_data(const T& data) const {
      Incident out = *this;
      out.data_ = data;
      return out;
    }

   private:
    friend class BrdfModel;
    Dir wo_;
    std::variant<std::monostate, models::Channels<models::Htsg>::Incident, models::Channels<models::OrenNayar>::Incident,
                 models::Channels<models::PoulinFournier>::Incident>
        data_;
  };
  Incident incident(const Dir& wo) const {
    Incident in;
    in.wo_ = wo;
    visit_member(*this, [&](const auto& m) {
      if constexpr (std::decay_t<decltype(m)>::kHasIncident) in.data_ = m.incident(wo);
    });
    return in;
  }
  double eval_luminance(const Dir& wi, const Incident& in) const {
    return visit_member(*this, [&](const auto& m) {
      using C = std::decay_t<decltype(m)>;
      if constexpr (C::kHasIncident) {
        if (const auto* data = std::get_if<typename C::Incident>(&in.data_)) return m.luminance(wi, in.wo_, *data);
      }
      return m.luminance(wi, in.wo_);
    });
  }

 private:
  ModelId id_ = ModelId::lambert;
  // One member per model (only the one named by id_ is meaningful): a few kilobytes,
  // trivially copyable, and no dispatch beyond the switch above.
  models::Channels<models::Lambert> lambert_;
  models::Channels<models::Lewis> lewis_;
  models::Channels<models::Blinn> blinn_;
  models::Channels<models::Ward> ward_;
  models::Channels<models::CookTorrance> cook_torrance_;
  models::MerlChannels merl_;
  models::Channels<models::AshikhminShirley> ashikhmin_shirley_;
  models::Channels<models::BeardMaxwell> beard_maxwell_;
  models::Channels<models::Coupled> coupled_;
  models::Channels<models::Htsg> htsg_;
  models::Channels<models::Lafortune> lafortune_;
  models::Channels<models::Minnaert> minnaert_;
  models::Channels<models::OrenNayar> oren_nayar_;
  models::Channels<models::Phong> phong_;
  models::Channels<models::PoulinFournier> poulin_fournier_;
  models::Channels<models::SchlickSingle> schlick_single_;
  models::Channels<models::SchlickDouble> schlick_double_;
  models::Channels<models::Strauss> strauss_;
};

inline bool BrdfModel::from_coefficients(ModelId id, const double* c, std::size_t n, const float* measured_rgb,
                                         BrdfModel* out) {
  return from_coefficients(id, c, n, models::Merl{measured_rgb, nullptr}, out);
}

inline bool BrdfModel::from_coefficients(ModelId id, const double* c, std::size_t n, const models::Merl& measured,
                                         BrdfModel* out) {
  if (static_cast<int>(id) >= kModelCount) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(c[i])) return false;
  BrdfModel m;
  m.id_ = id;
  bool ok = false;
  if (id == ModelId::merl) {
    ok = n == 0 && (measured.rgb != nullptr || measured.rgb_half != nullptr);
    m.merl_.table = measured;
  } else {
    ok = visit_member(m, [&](auto& channels) {
      if constexpr (std::is_same_v<std::decay_t<decltype(channels)>, models::MerlChannels>) {
        return false;
      } else {
        return channels.load(c, n);
      }
    });
  }
  if (!ok) return false;
  *out = m;
  return true;
}

}  // namespace brdfbake
