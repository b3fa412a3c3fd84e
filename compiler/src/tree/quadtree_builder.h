// Builds one slice: the adaptive quadtree of §3.1 over the equal-area disk, with fitted
// rejection rectangles (§3.8), safe bounds and the alias table of the leaves.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/material_library.h"

namespace brdfbake::compiler {

struct BuiltSlice {
  float theta = 0, phi = 0;
  std::vector<fb::Node> nodes;
  std::vector<fb::Leaf> leaves;
  double integral = 0;       // directional albedo (accurate quadrature): the pdf's normalisation
  double envelope = 0;       // Σ leaf area · bound (as stored, in float) over the whole disk
  fb::SliceHalf half = fb::SliceHalf::whole;  // the side of its symmetry axis stored, if one
  std::uint64_t evaluations = 0;
  std::uint32_t leaves_over_n_max = 0;  // leaves at the depth limit still accepting < 1/n_max
  bool below_least_peak = false;        // g > 0 somewhere but below 1e-30 everywhere: stored black
};

// A slice whose g stays below this everywhere is stored black (no leaf is picked, sample()
// reports a zero albedo): its bounds would be floats within a few powers of two of the smallest
// normal one (1.2e-38), where 8 significant bits are no longer kept and a Lafortune lobe of
// albedo 5e-57 baked with 1e26 mean trials.
constexpr double kLeastPeak = 1e-30;

// Builds the slice for incident direction (theta, phi). `seed` drives the bound probes.
BuiltSlice build_slice(const BrdfModel& brdf, float theta, float phi, DiskMap map, const BakeSettings& settings,
                       std::uint64_t seed, const std::string& label);

// The bound of a leaf (its rectangle) after probing: `bound` where random probes and a local
// search from the best of them find nothing above it, else 1.1 × the largest value a denser
// probing found. Every leaf build_slice stores went through it.
double probed_bound(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const fb::Leaf& leaf, double bound,
                    std::uint64_t seed, const std::string& label, std::uint64_t* evaluations);

// Incident angles of slice (t, p) of a material.
float slice_theta(int t, int theta_slices);

}  // namespace brdfbake::compiler
