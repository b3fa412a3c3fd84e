// The directional albedo of a measured table, ∫ f(wi, wo) cos θi dωi for the lookup the
// runtime samples (models::Merl: nearest bin, unmeasured entries 0). f is constant on each bin,
// so a rule that steps across bin edges without knowing where they are converges slowly
// (docs/accuracy.md). This one integrates over the half vector h, where
// every edge has a closed form:
//   wi = 2 (wo·h) h − wo, dωi = 4 (wo·h) dωh, cos θd = wo·h,
// so on the ring of half vectors at a fixed θh (inside one θh bin) the θd edges, the φd edges
// and the horizon wi.z = 0 are the roots of a cosine or of a sine-plus-cosine in φh, and
// between consecutive roots the integrand 4 sin θh (wo·h) (2 (wo·h) cos θh − cos θo) is a
// polynomial in cos φh: each ring is integrated exactly, piece by piece. Over θh the rule
// splits wherever the ring integral jumps or has a square-root end — at the θh edges and where
// a θd circle (θh = |θo ± θd|), a φd curve (sin θh = sin θo / sin φd) or the horizon
// (θh = π/4 ∓ θo/2) touches a ring — and takes short Gauss–Legendre panels between: what is
// left is a kink wherever two edges cross, an error quadratic in the panel length
// (measured_albedo.cpp; figures in docs/accuracy.md).
#pragma once

#include <cstdint>

#include "brdfbake/models/merl.h"
#include "brdfbake/vec.h"

namespace brdfbake::compiler {

// ∫ luminance(table(wi, wo)) cos θi dωi over the upper hemisphere for wo above the surface
// (only its elevation matters: the lookup is isotropic); adds the number of pieces looked up to
// `evaluations`. At exactly normal incidence the reader's φd is rounding noise; this takes φd
// bin 0 there.
double measured_albedo(const models::Merl& table, const Dir& wo, std::uint64_t* evaluations);

}  // namespace brdfbake::compiler
