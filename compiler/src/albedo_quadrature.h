// The directional albedo ∫ f_r(wi, wo) cos θi dωi of one slice, computed accurately: it is the
// normalisation of the pdf (pdf = f cos / albedo), so its error would bias every weight.
#pragma once

#include <cstdint>

#include "brdfbake/models.h"

namespace brdfbake::compiler {

// Polar quadrature on the equal-area disk (dω = 2 s ds dφ, cos θ = 1 − s²): Gauss–Legendre
// panels in s, the trapezoid rule in φ (spectrally accurate for a periodic integrand).
// `evaluations` receives the number of BRDF evaluations spent.
double directional_albedo(const BrdfModel& brdf, const Dir& wo, std::uint64_t* evaluations);

}  // namespace brdfbake::compiler
