// Helpers shared by the tests: temporary folders, baking a library given as JSON text.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/models.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"

namespace brdfbake::test {

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

 private:
  std::string dir_;
};

void write_text(const std::string& path, const std::string& text);
std::string read_bytes(const std::string& path);

// The built `brdfbake` command, run as other tools run it.
struct CliRun {
  int status = -1;
  std::string out, err;
};
// Runs `brdfbake ARGS` (ARGS as a shell would split them) with stdout and stderr captured in
// files of `dir`; status is the exit code.
CliRun brdfbake(const TempDir& dir, const std::string& args);
std::vector<std::string> lines(const std::string& text);

// Bakes `library_json` (written into `dir` as library.json) to `dir/out.brdfbake` with the
// compiler API and returns the baked file's path.
std::string bake_json(const TempDir& dir, const std::string& library_json, int threads = 2);

// Opens a baked file (serving wo between slices by `choice`, drawing with `sampler`) or fails the test.
std::unique_ptr<Library> open_library(const std::string& path, SliceChoice choice = SliceChoice::nearest,
                                      SliceSampler sampler = SliceSampler::rejection);

// At each elevation of `thetas_deg` (azimuth `phi_deg`), `samples` draws of m.sample() (PCG32
// seed 3) all succeed and follow m.pdf(): chi-square at Šidák-corrected 1 % over the
// elevations, the pdf integrating to 1 within 5e-3.
void expect_samples_follow_pdf(const Material& m, const std::vector<double>& thetas_deg, double phi_deg, int samples);

// The measured table m samples, as the runtime holds it (none unless merl).
models::Merl measured_table_of(const Material& m);

// Unit incident direction for angles in degrees; in double precision, for the compiler's parts.
Vec3 incident(double theta_deg, double phi_deg = 0);
Dir incident_dir(double theta_deg, double phi_deg = 0);
// A random direction above the surface, cos θ uniform in [min_cos, 1), azimuth uniform.
Dir random_upper_direction(detail::Pcg32& rng, double min_cos);

// The integrand of an albedo over half vectors h (polar angle θh, azimuth φh): f cos θi times
// dωi/dωh = 4 (wo·h) at the mirror wi = 2 (wo·h) h − wo, 0 where wi or h·wo falls below 0. The
// brute-force references sum it times sin θh dθh dφh on grids of their own.
double half_vector_integrand(const BrdfModel& brdf, const Dir& wo, double theta_h, double phi_h);

// ∫ pdf dω over the hemisphere by the midpoint rule on an n × n grid over the equal-area disk
// (dω = 2 dA): a check of a piecewise-constant pdf's normalisation, whose jumps the
// chi-square helper's adaptive rule resolves less well.
double pdf_integral_over_disk(const std::function<double(const Vec3&)>& pdf, int n);

// One library entry (JSON) parsed as the compiler parses it, with its evaluator. The evaluator
// borrows the spec's measured table, so the two are kept together, behind a pointer.
struct ParsedMaterial {
  compiler::MaterialSpec spec;
  BrdfModel brdf;
};
std::unique_ptr<const ParsedMaterial> parse_material(const std::string& entry);

}  // namespace brdfbake::test

namespace brdfbake::test {

// One material of the test catalogue: its library entry (JSON) and the angles worth testing.
struct CatalogueEntry {
  std::string name;
  std::string json;       // a materials[] entry
  bool anisotropic = false;
  bool expensive = false; // seconds per 10⁵ evaluations (htsg, poulin_fournier): fewer samples
};
// gtest prints a parameter by its name.
inline void PrintTo(const CatalogueEntry& c, std::ostream* os) { *os << c.name; }
// Every analytic model (and Ward's variants) at typical parameters.
const std::vector<CatalogueEntry>& analytic_catalogue();
// Every analytic model at the ends of its ranges: smooth and rough, exponents up to 10⁴,
// Ward α = 0.01, rim-unbounded models, RGB parameters, anisotropy.
const std::vector<CatalogueEntry>& stress_catalogue();
// Crests thinner than the evaluation image's spacing (compiler::crest_axes), all anisotropic.
const std::vector<CatalogueEntry>& crest_catalogue();
// The library JSON entries of the whole catalogue.
std::vector<std::string> catalogue_entries();
// A library with just `entries` (and optional "defaults" JSON).
std::string library_json(const std::vector<std::string>& entries, const std::string& defaults = "");

// Bound probe k of a leaf at fractions (u, v) of its sides, from two uniforms: uniform, except
// that every fourth hugs a side, one fraction crowded within ~1e-6 of 0 or 1 (t^20 from either
// end; x and y in turn) and the other uniform along it, where a fitted rectangle touches the
// rim and a lobe along the horizon hides. (Crowding both put those probes in the corners.)
inline void probe_fractions(double a, double b, int k, double* u, double* v) {
  *u = a, *v = b;
  if (k % 4 != 3) return;
  double& hugged = (k / 4) % 2 == 0 ? *u : *v;
  hugged = hugged < 0.5 ? 0.5 * std::pow(2 * hugged, 20) : 1 - 0.5 * std::pow(2 * (1 - hugged), 20);
}

// Grid steps of [lo, hi] rounded outwards but kept within [cell_lo, cell_hi] (grid points
// themselves): writes the corner step and the side minus one step. Leaves the compiler writes
// take fb::disk_rect of their square; tests place rectangles anywhere with this (and check
// disk_rect against it, applied to fit_rect_to_disk).
inline void encode_span(double lo, double hi, double cell_lo, double cell_hi, std::uint16_t* corner, std::uint16_t* side) {
  const double c0 = std::round((cell_lo + 1) / fb::kRectQuantum), c1 = std::round((cell_hi + 1) / fb::kRectQuantum);
  double k0 = std::max(c0, std::floor((lo + 1) / fb::kRectQuantum));
  double k1 = std::min(c1, std::ceil((hi + 1) / fb::kRectQuantum));
  if (k1 <= k0) {  // a degenerate span (the disk touches the cell in a point) still gets one step
    if (k0 + 1 <= c1) k1 = k0 + 1;
    else k0 = k1 - 1;
  }
  *corner = static_cast<std::uint16_t>(k0);
  *side = static_cast<std::uint16_t>(k1 - k0 - 1);
}

}  // namespace brdfbake::test
