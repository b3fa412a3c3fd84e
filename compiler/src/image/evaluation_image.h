// The dense evaluation image of one slice (§3.7): g = 2 cos θ f(wi, wo) sampled on a vertex
// grid over [−1, 1]² of the equal-area disk, reduced to per-cell bounds and integrals, with
// pyramids so the quadtree reads any node's max and sum in O(1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfbake/disk_map.h"
#include "brdfbake/models.h"

namespace brdfbake::compiler {

// The image's tables live in thread-local scratch that the next image built on the same thread
// reuses (a bake builds its slices one after another): only the newest image of a thread may be
// read, and reading an older one throws std::logic_error rather than returning the newer's values.
class EvaluationImage {
 public:
  // Cells per side for a depth limit: 256 up to depth 6 (a shallower tree is bounded from the
  // default depth's image), 4 per finest leaf beyond. The coarsest: half that where it still
  // leaves 4 per finest leaf.
  static int resolution_for(int max_depth);
  static int coarsest_resolution_for(int max_depth);

  // Evaluates the model for incident direction `wo`; throws InputError (with `label`) when f is
  // NaN, infinite or negative at some direction. With coarsest = resolution / 2, the image
  // stays at that resolution when it resolves the slice's g, its vertices interpolated where a
  // grid half as fine again resolves g (analytic models only).
  EvaluationImage(const BrdfModel& brdf, const Dir& wo, DiskMap map, int resolution, const std::string& label,
                  int coarsest = 0);

  int resolution() const { return res_; }
  DiskMap map() const { return map_; }
  std::uint64_t evaluations() const { return evaluations_; }
  // Max bound and summed integral of the cells of node (ix, iy) at `depth`.
  double node_bound(int depth, int ix, int iy) const;
  double node_integral(int depth, int ix, int iy) const;
  // The whole disk's integral (trapezoid rule): the slice's albedo to within a few per cent,
  // which scales the albedo rules' tolerances and cross-checks their result.
  double integral() const { return node_integral(0, 0, 0); }
  // The largest bound times the area of a cell of the default depth's 256 grid, whatever this
  // image's resolution: where it is a sizeable share of the albedo, a lobe narrower than such a
  // cell holds it, which the albedo rules must look for (albedo_quadrature.cpp).
  double peak_cell_mass() const { return node_bound(0, 0, 0) * (2.0 / 256) * (2.0 / 256); }
  // integral() made a check on the albedo quadrature: interpolated vertices evaluated and the
  // cells whose integral is least certain integrated on a fine grid (see the .cpp). Adds its
  // evaluations to *evaluations.
  double checked_integral(const BrdfModel& brdf, const Dir& wo, const std::string& label, std::uint64_t* evaluations) const;
  // For a model of parallel cylinders whose image was interpolated from a sparse grid: its
  // kinks ψ over the whole half turn (cross_section_kinks), which it looked along; else empty.
  const std::vector<double>& cross_section_kinks() const { return kinks_; }
  // The largest g the image shows on the ring of directions with cos θ = z (bilinear between
  // the vertices inside the disk, every half cell along the circle). When no vertex of the
  // cells it crosses exceeds `below`, returns that cheaper bound (≤ below) instead. Anisotropic
  // models without a cross-section axis only (0 for the others).
  double ring_peak(double z, double below) const;

 private:
  // The constructor's passes, in order.
  void evaluate_vertices(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label,
                         bool mirrored, bool try_coarse);
  void record_radial_peaks(const BrdfModel& brdf);  // radial_peak_, for ring_peak
  void measure_curvature(bool mirrored);            // each vertex's second differences
  void allocate_levels();                           // the pyramid's offsets and tables
  // Level 0's bounds and integrals from the vertices, subgrids where they cannot be trusted.
  void bound_cells(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label,
                   bool mirrored);
  struct SubgridEdges;
  double subgrid_bound(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label,
                       int i, int j, double curv, SubgridEdges* edges);
  // The cells around the mirror direction and around wo (retro-reflection), by g there.
  void raise_around_points(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label);
  // The cells the ring cos θi = cos θo crosses, by g sampled along it (compiler::kinks_at_equal_elevation).
  void raise_along_equal_elevation(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label);
  // The crests (compiler::crest_axes, with `crests`) or the planes ψ = steps[k] about the
  // cross-section axis where a narrow lobe steps (cross_section_lobe_steps): the cells they
  // cross are bounded by the peaks of g along their edges, found in `search_steps` steps.
  void raise_along_crest(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const std::string& label,
                         bool crests, const std::vector<double>& steps, int search_steps);
  void raise_grazing_band(const BrdfModel& brdf, const BrdfModel::Incident& incident, const std::string& label);
  void raise_near_horizon(const BrdfModel& brdf, const Dir& wo);
  void build_pyramid();  // levels 1 and up from level 0
  double bin_bound(const models::Merl& table, int i, int j) const;  // measured data: cell (i, j) by its bins
  void raise_cell(int i, int j, double g);  // bound of cell (i, j) at least g, if it is in the disk
  int cell_of(double p) const;              // the column (row) of the cell holding x (y) = p, clamped to the grid
  // g at grid point (px, py), or at (py, px) while the image is built transposed.
  double grid_value(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, double px, double py,
                    const std::string& label) const;
  void transpose_level_zero();  // vertices, level-0 bounds and integrals back to (x, y)

  void check_current() const;            // throws if a newer image reuses the scratch
  double radius_of(double z) const;      // disk radius of the directions with cos θ = z
  double vertex_g(int i, int j) const;   // g at vertex (i, j) if it lies inside the disk, else 0

  std::uint64_t generation_ = 0;  // which image of its thread this is
  int res_ = 0, levels_ = 0;
  bool transposed_ = false;    // while building a slice symmetric about x = 0 (see the constructor)
  // Whether interpolated vertices come from the sparse grid (a coarse image kept) rather than
  // from the evaluated coarse grid (a fine one): checked_integral evaluates the former.
  bool sparse_interpolation_ = false;
  DiskMap map_ = DiskMap::equal_area;
  std::uint64_t evaluations_ = 0;
  // level 0: res² cells; level L: (res >> L)² cells; stored back to back.
  std::vector<double>& vertices_;   // thread-local storage reused across slices
  std::vector<double>& bound_;
  std::vector<double>& integral_;
  std::vector<double> radial_peak_;  // max vertex g per half-cell band of radius
  std::vector<double> kinks_;        // see cross_section_kinks()
  std::vector<std::size_t> level_offset_;
};

// Whether the slice of incident direction wo is symmetric about the plane y = 0 (a model
// unchanged by that mirror, wo in the plane): its image, probes and albedo rings then evaluate
// one half and mirror the other.
inline bool slice_mirrored(const BrdfModel& brdf, const Dir& wo) { return brdf.mirror_symmetric() && wo.y == 0; }
// Whether it is symmetric about x = 0 instead (wo.x = 0, wo.y ≠ 0, so never both: the slices at
// φ = 90°, which fb::slice_incident makes exact): a model unchanged by the y mirror is by a half
// turn too (BrdfModel::mirror_symmetric), so by the x mirror. The image, the probes and the
// ring and half-vector albedo rules use it.
inline bool slice_mirrored_x(const BrdfModel& brdf, const Dir& wo) { return brdf.mirror_symmetric() && wo.x == 0 && wo.y != 0; }

// g at disk point p for the incident direction of `incident` (brdf.incident(wo)), with the checks
// every bake applies to a value (used by the probes).
double disk_function(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, double px, double py,
                     const std::string& label);

}  // namespace brdfbake::compiler
