// The BRDF models brdfbake can bake, behind one value type. Header-only: the compiler builds
// the quadtrees from these evaluators and the runtime evaluates the same code while sampling.
// Adding a model: a header in models/, an enum value here and in schema/baked_library.fbs, a
// case in BrdfModel, and its parameter table in compiler/src/model_parameters.cpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "brdfbake/models/blinn.h"
#include "brdfbake/models/cook_torrance.h"
#include "brdfbake/models/lambert.h"
#include "brdfbake/models/lewis.h"
#include "brdfbake/models/merl.h"
#include "brdfbake/models/ward.h"
#include "brdfbake/vec.h"

namespace brdfbake {

// Model ids; the values are those of the file format (brdfbake::fb::Model).
enum class ModelId : std::uint8_t { lambert = 0, lewis = 1, blinn = 2, ward = 3, cook_torrance = 4, merl = 5 };
inline constexpr int kModelCount = 6;

// One material's BRDF: a model id and its coefficients. Small, copyable, no allocation; a
// merl model borrows its table (the baked file's, or the compiler's).
class BrdfModel {
 public:
  BrdfModel() = default;

  // Builds the model from the coefficient vector stored in a baked file (layout documented in
  // each models/*.h). Returns false when the count or a value does not fit the model.
  static bool from_coefficients(ModelId id, const double* c, std::size_t n, const float* measured_rgb,
                                BrdfModel* out);

  ModelId id() const { return id_; }
  // True when f(wi, wo) depends on the azimuth of wo, not only on the angle between azimuths.
  bool anisotropic() const { return id_ == ModelId::ward && ward_.alpha_x != ward_.alpha_y; }

  // f_r(wi, wo) (RGB) and its luminance, the function the sampler follows. Zero below the horizon.
  Rgb eval_rgb(const Dir& wi, const Dir& wo) const {
    if (id_ == ModelId::merl) return merl_.eval_rgb(wi, wo);
    const float v = static_cast<float>(eval_luminance(wi, wo));
    return {v, v, v};
  }
  double eval_luminance(const Dir& wi, const Dir& wo) const {
    switch (id_) {
      case ModelId::lambert: return lambert_.eval(wi, wo);
      case ModelId::lewis: return lewis_.eval(wi, wo);
      case ModelId::blinn: return blinn_.eval(wi, wo);
      case ModelId::ward: return ward_.eval(wi, wo);
      case ModelId::cook_torrance: return cook_torrance_.eval(wi, wo);
      case ModelId::merl: return merl_.eval(wi, wo);
    }
    return 0.0;
  }

 private:
  ModelId id_ = ModelId::lambert;
  // One member per model (only the one named by id_ is meaningful): a few hundred bytes,
  // trivially copyable, and no variant dispatch beyond the switch above.
  models::Lambert lambert_;
  models::Lewis lewis_;
  models::Blinn blinn_;
  models::Ward ward_;
  models::CookTorrance cook_torrance_;
  models::Merl merl_;
};

inline bool BrdfModel::from_coefficients(ModelId id, const double* c, std::size_t n, const float* measured_rgb,
                                         BrdfModel* out) {
  BrdfModel m;
  m.id_ = id;
  auto need = [&](std::size_t k) { return n == k; };
  switch (id) {
    case ModelId::lambert:
      if (!need(1)) return false;
      m.lambert_ = models::Lambert{c[0]};
      break;
    case ModelId::lewis:
      if (!need(3)) return false;
      m.lewis_ = models::Lewis{c[0], c[1], c[2]};
      break;
    case ModelId::blinn:
      if (!need(3)) return false;
      m.blinn_ = models::Blinn{c[0], c[1], c[2]};
      break;
    case ModelId::ward:
      if (!need(5) || !(c[2] > 0) || !(c[3] > 0) || !(c[4] == 0 || c[4] == 1 || c[4] == 2)) return false;
      m.ward_ = models::Ward{c[0], c[1], c[2], c[3], static_cast<models::WardVariant>(static_cast<int>(c[4]))};
      break;
    case ModelId::cook_torrance:
      if (!need(6) || !(c[2] > 0)) return false;
      m.cook_torrance_ = models::CookTorrance{c[0], c[1], c[2], c[3], c[4], c[5] != 0};
      break;
    case ModelId::merl:
      if (!need(0) || measured_rgb == nullptr) return false;
      m.merl_ = models::Merl{measured_rgb};
      break;
    default: return false;
  }
  *out = m;
  return true;
}

}  // namespace brdfbake
