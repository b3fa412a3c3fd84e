// The directional albedo ∫ f_r(wi, wo) cos θi dωi of one slice, computed accurately: it is the
// normalisation of the pdf (pdf = f cos / albedo), so its error would bias every weight.
#pragma once

#include <cstdint>

#include "brdfbake/models.h"
#include "image/evaluation_image.h"

namespace brdfbake::compiler {

// Polar quadrature: rings about the normal, each by the trapezoid rule in φ (spectrally
// accurate for a periodic integrand) with its azimuths doubled until its error estimate fits
// its share of the tolerance; the radii by adaptive Gauss–Kronrod in u = (2/π) asin sqrt(cos θ),
// cut at the mirror elevation, to a 3e-6 relative error estimate (albedo_quadrature.cpp).
// `thorough` takes fixed Gauss–Legendre radii graded
// towards the mirror elevation and the normal instead, every ring from 512 azimuths with a
// 1e-7 tolerance (for a lobe the first pass may have stepped over). With the slice's
// evaluation `image`, whose integral also scales the first pass's tolerances, a ring whose
// nodes all stay far below the peak the image shows on it (a lobe between the nodes, away from
// the mirror azimuth where they crowd: a narrow anisotropic lobe crossing a grazing ring) keeps
// doubling until its nodes find that peak. `evaluations` receives the number of BRDF evaluations spent.
double ring_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                   const EvaluationImage* image = nullptr);

// The albedo by the rule that suits the model and wo: piece by piece over its bins for measured
// data (measured_albedo.h); about the cylinders' axis for models with one (axial_albedo.h); over
// the half vector for models with a crest, in the thorough pass and at grazing wo,
// 2 cos θo < 0.05 (half_vector_albedo.h); rings about the normal otherwise.
double directional_albedo(const BrdfModel& brdf, const Dir& wo, bool thorough, std::uint64_t* evaluations,
                          const EvaluationImage* image = nullptr);

// Whether a slice image's integral is a check on directional_albedo's first pass: not for
// measured data (its rule integrates the bins exactly) nor for a crest the half-vector rule
// follows, which the image cannot integrate (see the .cpp).
bool image_checks_albedo(const BrdfModel& brdf);

}  // namespace brdfbake::compiler
