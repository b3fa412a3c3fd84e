// The directional albedo ∫ f_r(wi, wo) cos θi dωi of one slice, computed accurately: it is the
// normalisation of the pdf (pdf = f cos / albedo), so its error would bias every weight.
#pragma once

#include <cstdint>

#include "brdfbake/models.h"
#include "evaluation_image.h"

namespace brdfbake::compiler {

// Polar quadrature in t = sqrt(cos θ) (dω = 2t dt dφ): Gauss–Legendre panels in t, the
// trapezoid rule in φ (spectrally accurate for a periodic integrand), each ring's azimuths
// doubled until the ring's error estimate fits its share of a 1e-5 relative tolerance. In t, f ~ 1/sqrt(cos θ)
// at the rim (Ward) and f ~ 1/cos θ (Ward–Dür) leave a smooth integrand f cos θ 2t.
// `thorough` starts every ring at 512 azimuths with a 100× tighter tolerance (for a lobe the
// first pass may have stepped over). With the slice's evaluation `image`, a ring whose nodes all
// stay far below the peak the image shows on it (a lobe between the nodes, away from the mirror
// azimuth where they crowd: a narrow anisotropic lobe crossing a grazing ring) keeps doubling
// until its nodes find that peak. `evaluations` receives the number of BRDF evaluations spent.
double ring_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                   const EvaluationImage* image = nullptr);

// The albedo by the rule that suits the model and wo: about the cylinders' axis for models with
// one (axial_albedo.h); over the half vector for models with a ridge and for analytic models at
// grazing wo, 2 cos θo < 0.05 (half_vector_albedo.h); rings about the normal otherwise.
double directional_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                          const EvaluationImage* image = nullptr);

}  // namespace brdfbake::compiler
