// Where a model of parallel cylinders (compiler::cross_section_axis) kinks for one wo: its
// shadows and masking switch at fixed angles ψ of wi about the axis, so f is smooth in wi
// except across the planes ψ = ψ_k through the axis. The axial albedo cuts its outer integral
// there; the evaluation image looks along them for the tents its interpolation would flatten.
// A lobe narrower than any grid also steps along such planes, where its centre crosses an end
// of the lit cylinder arc; the image bounds the cells they cross by searching their edges.
#pragma once

#include <vector>

#include "brdfbake/models.h"

namespace brdfbake::compiler {

// The ψ in (from, to) where brdf.cross_section_regime changes, ascending: every change seen
// between 512 scan points, bisected to 1e-13 (a regime narrower than a scan step, 0.35° over
// the half turn, may be missed).
std::vector<double> cross_section_kinks(const BrdfModel& brdf, const BrdfModel::Incident& incident, double from, double to);
// How far inside ±π/2 the scans of the whole half turn start: the same range, the same kinks
// (the evaluation image's serve the axial albedo).
constexpr double kKinkInset = 1e-12;
// The ψ in (from, to) where a lobe narrower than any grid steps (brdf.cross_section_lobe_regime
// changes), found the same way; none for broader lobes.
std::vector<double> cross_section_lobe_steps(const BrdfModel& brdf, const BrdfModel::Incident& incident, double from, double to);

// The side of the plane ψ = psi_k a direction lies on, from its components across the axis in
// the surface (u) and along the normal (z): sign of sin(ψ − ψ_k) times the length of (u, z).
inline double kink_side(double u, double z, double cos_k, double sin_k) { return u * cos_k - z * sin_k; }

}  // namespace brdfbake::compiler
