// The directional albedo of a model with a ridge (Schlick's anisotropy at small p: a crest
// along h.x = 0 whose width in wi shrinks to nothing at the mirror direction, where its lobe
// peaks). Rings about the normal cross that crest at azimuths no node sits on and, at the
// mirror direction, at every width at once: the ring quadrature overestimated such an albedo
// by 1.1 % (p 0.02, r 0.05 at 60°). In half-vector coordinates the crest is the fixed
// azimuths φh = ±π/2 and keeps its width: adaptive Gauss–Kronrod in θh, and in φh on every
// ring between the crest and the horizon's arc ends.
#pragma once

#include <cstdint>

#include "brdfbake/models.h"
#include "evaluation_image.h"

namespace brdfbake::compiler {

// ∫ f cos θi dωi to a relative error estimate of 1e-5 (1e-7 when `thorough`); adds the
// evaluations spent to `evaluations`.
double half_vector_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations);

}  // namespace brdfbake::compiler
