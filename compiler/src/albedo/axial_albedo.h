// The directional albedo in coordinates about an axis in the surface, for models of parallel
// cylinders (compiler::cross_section_axis): wi at angle λ out of the cross-section plane and
// ψ within it. Their shadows and masking switch at fixed ψ, so f kinks along whole lines of
// the (ψ, λ) square, and every lobe peaks at λ = −λo (reflection about a normal across the
// axis keeps the component along it). Rings about the normal cross those kinks at every
// radius: for Poulin–Fournier they spent 3.5× the evaluations of this rule (n 50, 10 × 5
// slice directions) and, for n 10⁴, were 6.3e-3 high at 80°, φ 112.5° and 5.2e-4 at 80°, φ 90°, where
// this rule and the thorough half-vector rule agree to 2e-9.
#pragma once

#include <cstdint>

#include "brdfbake/models.h"
#include "image/evaluation_image.h"

namespace brdfbake::compiler {

// ∫ f cos θi dωi to a relative error estimate of 1e-4 (1e-7 when `thorough`; with the cuts at
// the model's kinks the estimate is pessimistic, see axial_albedo.cpp) for a model with a
// cross-section axis; adds the evaluations spent to `evaluations`. The slice's evaluation
// `image`, if given, supplies the first estimate that scales the tolerance.
double axial_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                    const EvaluationImage* image = nullptr);

}  // namespace brdfbake::compiler
