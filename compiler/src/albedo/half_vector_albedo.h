// The directional albedo over the half vector, for what rings about the normal cannot follow:
// a crest (Schlick's anisotropy at small p, a crest along h.x = 0 whose width in wi shrinks
// to nothing at the mirror direction, where its lobe peaks: rings overestimated such an albedo
// by 1.1 % at p 0.02, r 0.05, 60°) and a lobe squeezed against the horizon at grazing wo. In
// half-vector coordinates the crest is the fixed azimuths φh = ±π/2 and a lobe about h = n
// keeps its shape: adaptive Gauss–Kronrod in θh, and in φh on every ring's arc above the
// horizon (see the .cpp for where the arcs are cut).
#pragma once

#include <cstdint>

#include "brdfbake/models.h"
#include "image/evaluation_image.h"

namespace brdfbake::compiler {

// ∫ f cos θi dωi to a relative error estimate of 1e-5 (1e-7 when `thorough`); adds the
// evaluations spent to `evaluations`. The slice's evaluation `image`, if given, supplies the
// first estimate that scales the tolerance.
double half_vector_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                          const EvaluationImage* image = nullptr);

}  // namespace brdfbake::compiler
