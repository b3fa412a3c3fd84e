#include "image/evaluation_image.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/disk_map.h"
#include "model/bake_model.h"
#include "model/cross_section_kinks.h"
#include "image/disk_geometry.h"

namespace brdfbake::compiler {
namespace {

// How far a cell's bound reaches past what its corners show. The max of a C² function over a
// cell exceeds its corner max by at most h²|f''|/8 per axis; the second differences measure
// h²|f''|, and we take twice the theory. For measured (piecewise-constant) data the max over
// the cell's neighbours is taken too, which covers a bin step within one cell of a sample, and
// the bins its corners span (bin_bound). A relative margin absorbs the rest; the random probes
// of the quadtree builder check the result.
constexpr double kCurvatureFactor = 0.25;
constexpr double kRelativeMargin = 1.01;

[[noreturn]] void bad_value(const std::string& label, const Dir& wi, const Dir& wo, double f) {
  std::ostringstream s;
  s.precision(9);
  s << label << ": f_r is " << (std::isnan(f) ? "NaN" : std::isinf(f) ? "infinite" : "negative") << " (" << f << ") at wi = ("
    << wi.x << ", " << wi.y << ", " << wi.z << ") for wo = (" << wo.x << ", " << wo.y << ", " << wo.z << ")";
  throw InputError(s.str());
}

// Area of the cell [x0, x0+h]² inside the disk; the exact formula only where the circle cuts it.
double cell_disk_area(double x0, double y0, double h) {
  const double nx = std::min(std::fabs(x0), std::fabs(x0 + h)), ny = std::min(std::fabs(y0), std::fabs(y0 + h));
  const double fx = std::max(std::fabs(x0), std::fabs(x0 + h)), fy = std::max(std::fabs(y0), std::fabs(y0 + h));
  const double near2 = (x0 < 0 && x0 + h > 0 ? 0 : nx * nx) + (y0 < 0 && y0 + h > 0 ? 0 : ny * ny);
  if (near2 >= 1.0) return 0.0;
  if (fx * fx + fy * fy <= 1.0) return h * h;
  return rect_disk_area(x0, y0, x0 + h, y0 + h);
}

}  // namespace

namespace {
// g at direction wi for the model's value f there, after f has passed the checks every bake applies.
double checked_g(double f, const Dir& wi, const Dir& wo, DiskMap map, const std::string& label) {
  if (!(f >= 0) || !std::isfinite(f)) bad_value(label, wi, wo, f);
  return disk_function_value(map, wi, f);
}
double checked_disk_value(const BrdfModel& brdf, const Dir& wi, const BrdfModel::Incident& incident, DiskMap map, const std::string& label) {
  return checked_g(brdf.eval_luminance(wi, incident), wi, incident.wo(), map, label);
}
}  // namespace

double disk_function(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, double px, double py, const std::string& label) {
  return checked_disk_value(brdf, disk_to_direction(map, px, py), incident, map, label);
}

namespace {
// g at disk point p for measured data, the same value as disk_function, with the bin it reads.
double measured_disk_value(const models::Merl& table, const BrdfModel::Incident& incident, DiskMap map, double px, double py,
                           const std::string& label, models::MerlBin* bin) {
  const Dir wi = disk_to_direction(map, px, py);
  *bin = models::merl_bin(wi, incident.wo());
  return checked_g(table.luminance_at(models::merl_offset(bin->theta_h, bin->theta_d, bin->phi_d)), wi, incident.wo(), map, label);
}

// Scratch reused by every image a thread builds: slices are built back to back, and fresh
// multi-megabyte vectors per slice cost more in page faults than the evaluations.
struct Scratch {
  std::vector<double> vertices, curvature, concavity, bound, integral, crest_side, shared_edge, predicted;
  std::vector<int> shared_edge_row;
  std::vector<std::uint64_t> kink_sides;
  std::vector<unsigned char> known, vertex_known, refine, crest_cell;
  std::vector<models::MerlBin> bins;  // per vertex, measured data only
};
thread_local Scratch scratch;
thread_local std::uint64_t newest_image = 0;  // generation of the image that owns the scratch
// Vertices outside the disk take the value just inside the rim in their direction (exactly
// at the rim z = 0 and every model returns 0, which would hide the value next to it). The rim
// is at cos θ ≈ 2e-7 on either map: radius 1 − 1e-7 on the equal-area one, 1 − 2e-14 on the
// projected one, where 1 − 1e-7 left the last 0.026° unseen (cos θ 4.5e-4), and
// Poulin–Fournier's shadows changed there (g 1.19× a leaf bound at cos θ 1e-4).
double rim_radius(DiskMap map) { return map == DiskMap::projected ? 1.0 - 2e-14 : 1.0 - 1e-7; }
void pull_inside_rim(DiskMap map, double* px, double* py) {
  const double r2 = *px * *px + *py * *py, rim = rim_radius(map);
  if (r2 > rim * rim) {
    const double k = rim / std::sqrt(r2);
    *px *= k, *py *= k;
  }
}
// A cell's bound is its corners' max plus a margin from the second differences, which assumes
// g is resolved: a lobe or crest about as narrow as the spacing bends more between the vertices
// than they show. The measure here: the margin a vertex's concavity would give, as a share of
// the largest value around it. A cell where it exceeds kUnresolvedCell at a corner takes the
// max over a subgrid (as rim cells do): Ward–Dür αx 0.01, αy 0.3 at 84°, φ 67.5° has a crest
// 1.5 cells wide on the 256 grid whose crest, 35 % above the vertices beside it, left a leaf
// bound 1.1 % under g. A coarse grid where it exceeds kUnresolvedGrid at any vertex where g
// matters (its 3×3 neighbourhood reaches kNegligible of the peak) is refined: the same crest on
// a 128 grid, subgrids or not, left leaf bounds 2e-3 under g. On 128 grids the measure's
// largest value a slice is 0.009 (median), 0.033 (90th percentile) over the paper's models
// without Poulin–Fournier, whose shadows near the rim give 0.064 and 0.107; such slices keep
// the coarse grid, their bent cells subgridded (no probe over a bound since: docs/accuracy.md).
constexpr double kUnresolvedCell = 0.05;
constexpr double kUnresolvedGrid = 0.15;
constexpr double kNegligible = 0.01;
// How far g bends down at a vertex: the negative parts of its second differences dx, dy. Only
// where g is concave can its max over a cell exceed the corners' (a convex tail peaks at one).
double bends_down(double dx, double dy) { return std::max(0.0, -dx) + std::max(0.0, -dy); }
template <class At>
double concavity(const At& at, int i, int j) {
  const double c = at(i, j);
  return bends_down(at(i + 1, j) - 2 * c + at(i - 1, j), at(i, j + 1) - 2 * c + at(i, j - 1));
}
template <class At>
double peak_of(const At& at, int side) {
  double peak = 0;
  for (int j = 0; j <= side; ++j)
    for (int i = 0; i <= side; ++i) peak = std::max(peak, at(i, j));
  return peak;
}
// Whether interior vertex (i, j) of a grid with spacing h shows g unresolved there (the test
// resolves() applies; false for vertices it does not look at).
template <class At>
bool vertex_unresolved(const At& at, int i, int j, double h, double peak) {
  const double px = -1 + i * h, py = -1 + j * h, rim_band = 1 - 2 * h;
  if (px * px + py * py >= rim_band * rim_band) return false;
  // The neighbourhood's max is at least the vertex's own value: a vertex that bends too little
  // against that is resolved without the max (most of them; the test runs on every vertex).
  const double bend = kCurvatureFactor * concavity(at, i, j);
  if (!(bend > kUnresolvedGrid * at(i, j))) return false;
  double local = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) local = std::max(local, at(i + di, j + dj));
  if (!(local >= kNegligible * peak) || !(local > 0)) return false;
  return bend > kUnresolvedGrid * local;
}
// Whether the vertex grid of `side` cells resolves g well enough to keep. Only vertices inside
// the disk and two steps from its rim: beyond it the values are continued from the rim (and
// zero past the evaluated reach), and towards it g falls to 0 with cos θ, which makes a smooth
// function's concavity large beside its value (Ward α 0.2 at 60°: 5.3 % at radius 0.993).
// The cells there take subgrids anyway: those cut by the rim always, the others where their
// own corners show them unresolved.
bool resolves(const std::vector<double>& v, int side, bool mirrored) {
  const int n = side + 1;
  auto at = [&](int i, int j) { return v[std::size_t(j) * n + i]; };
  const double h = 2.0 / side, peak = peak_of(at, side);
  // A mirrored grid's rows above the middle copy those below, neighbours and all: the lower
  // half and the middle row decide.
  const int last = mirrored ? side / 2 + 1 : side;
  for (int j = 1; j < last; ++j)
    for (int i = 1; i < side; ++i)
      if (vertex_unresolved(at, i, j, h, peak)) return false;
  return true;
}
// The cells of a `side`-cell grid whose midpoints must be evaluated rather than interpolated:
// within one cell of a vertex where the grid does not resolve g, and every cell reaching into
// the rim band resolves() does not look at (there g falls to 0 with cos θ, or is continued
// from the rim).
template <class At>
void mark_unresolved(const At& at, int side, std::vector<unsigned char>* refine) {
  const double h = 2.0 / side, peak = peak_of(at, side), rim_band = 1 - 2 * h;
  refine->assign(std::size_t(side) * side, 0);
  auto mark = [&](int ci, int cj) {
    if (ci >= 0 && cj >= 0 && ci < side && cj < side) (*refine)[std::size_t(cj) * side + ci] = 1;
  };
  for (int j = 1; j < side; ++j)
    for (int i = 1; i < side; ++i)
      if (vertex_unresolved(at, i, j, h, peak))
        for (int cj = j - 2; cj <= j + 1; ++cj)
          for (int ci = i - 2; ci <= i + 1; ++ci) mark(ci, cj);
  for (int cj = 0; cj < side; ++cj)
    for (int ci = 0; ci < side; ++ci) {
      const double fx = std::max(std::fabs(-1 + ci * h), std::fabs(-1 + (ci + 1) * h));
      const double fy = std::max(std::fabs(-1 + cj * h), std::fabs(-1 + (cj + 1) * h));
      if (fx * fx + fy * fy > rim_band * rim_band) mark(ci, cj);
    }
}

// The curvature test above is blind to a crest that runs between a grid's vertices (both
// sides show its flanks, neither bends): Ward–Dür αx 0.01, αy 0.3 at 38°, φ 67.5° has one
// nearly along a column of the 128 grid, at 0.02 % of the slice's peak, which fine vertices
// interpolated from that grid left up to 16 % above its cells' bounds. What the fine grid's
// interpolation would miss shows in what the sparse grid's did, measured at every coarse
// vertex: where that miss exceeds kInterpolationMiss of the largest value around it, the
// cells within one cell of it get their fine vertices, whatever the slice's peak (a bound must
// hold where g is small too). 1 %, the bounds' relative margin: the fine grid is interpolated
// only where even the sparse one was within it. Over the stress catalogue at 90 slices that
// left the mean trials of every material within +0.04 % of the full grid's and no probe over a
// bound (32 a leaf), for 14 % fewer evaluations; 10 % left a crest's cells 2.8 % under it.
constexpr double kInterpolationMiss = 0.01;
template <class At>
void mark_interpolation_misses(const At& at, const std::vector<double>& predicted, int side, int last_row,
                               std::vector<unsigned char>* refine) {
  for (int j = 1; j <= last_row && j < side; ++j)
    for (int i = 1; i < side; ++i) {
      const double miss = std::fabs(at(i, j) - predicted[std::size_t(j) * (side + 1) + i]);
      if (!(miss > 0)) continue;  // a sparse vertex, or g bilinear there
      double local = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) local = std::max(local, at(i + di, j + dj));
      if (!(miss > kInterpolationMiss * local)) continue;
      for (int cj = std::max(0, j - 2); cj <= std::min(side - 1, j + 1); ++cj)
        for (int ci = std::max(0, i - 2); ci <= std::min(side - 1, i + 1); ++ci) (*refine)[std::size_t(cj) * side + ci] = 1;
    }
}

// Vertex (i, j) interpolated bilinearly from the vertices at multiples of `step` around it
// (read through at; the last row and column are at `last`).
template <class At>
double bilinear_from(const At& at, int i, int j, int step, int last) {
  const int i0 = i / step * step, j0 = j / step * step, i1 = std::min(i0 + step, last), j1 = std::min(j0 + step, last);
  const double tx = double(i - i0) / step, ty = double(j - j0) / step;
  return (1 - ty) * ((1 - tx) * at(i0, j0) + tx * at(i1, j0)) + ty * ((1 - tx) * at(i0, j1) + tx * at(i1, j1));
}

// A model of parallel cylinders kinks across the planes ψ = ψ_k through its axis
// (cross_section_kinks.h), and a kink between two rising slopes is a tent whose top lies on
// the plane: vertices either side show the slopes, neither bends by much, and the grid
// interpolated from them flattens it (Poulin–Fournier n 222, spacing 0.014, height 0.88 at 1°,
// φ 90°: a tent 12 % above the sparse grid, between two of its rows, left a leaf bound 2 %
// under g). So every edge of the grid a kink crosses has g evaluated where it crosses (found
// by bisection on the side of the plane, no evaluation), and where that exceeds the edge's
// linear interpolation by kInterpolationMiss of the largest of the three values, the cells
// around both ends get their finer vertices, as for an interpolation miss. Only edges inside
// the disk: rim cells take subgrids anyway. A valley (g below the interpolation) cannot lower a
// bound and is left alone. On the sparse grid only: a tent's miss shrinks with the edge, so
// one the sparse edges show within 1 % the coarse ones show within ~1 % too (the same test
// on the coarse grid refined cells for 204 more evaluations of the paper's shape's 8.7 M,
// at 0.7 % of its bake's time).
struct KinkPlanes {
  double tx = 1, ty = 0;             // the axis
  std::vector<double> cos_k, sin_k;  // of each kink's ψ_k
};
// (u, z) of a direction: its components across the axis in the surface and along the normal.
void cross_section_components(const KinkPlanes& k, const Dir& w, double* u, double* z) {
  *u = -w.x * k.ty + w.y * k.tx, *z = w.z;
}
// Bisection steps for where a kink crosses an edge: to 2^-16 of it, far finer than a tent
// (whose top moves g by its slope times that).
constexpr int kKinkCrossingSteps = 16;
template <class At, class Direction, class G>
void mark_kink_misses(const At& at, int side, int last_row, double h, const KinkPlanes& planes, Direction&& direction,
                      G&& g_at, std::vector<std::uint64_t>* scratch_sides, std::vector<unsigned char>* refine) {
  const int kinks = static_cast<int>(planes.cos_k.size()), words = (kinks + 63) / 64, n = side + 1;
  if (kinks == 0) return;
  auto inside = [&](int i, int j) {
    const double px = -1 + i * h, py = -1 + j * h;
    return px * px + py * py < 1.0;
  };
  auto side_of = [&](const Dir& w, int k) {
    double u, z;
    cross_section_components(planes, w, &u, &z);
    return kink_side(u, z, planes.cos_k[std::size_t(k)], planes.sin_k[std::size_t(k)]);
  };
  // Per vertex inside the disk, bit k of its words: whether it lies on the positive side of kink k.
  std::vector<std::uint64_t>& sides = *scratch_sides;
  sides.assign(std::size_t(words) * n * n, 0);
  for (int j = 0; j <= last_row; ++j)
    for (int i = 0; i <= side; ++i) {
      if (!inside(i, j)) continue;
      const Dir w = direction(-1 + i * h, -1 + j * h);
      std::uint64_t* bits = &sides[std::size_t(words) * (std::size_t(j) * n + i)];
      for (int k = 0; k < kinks; ++k)
        if (side_of(w, k) > 0) bits[k / 64] |= std::uint64_t(1) << (k % 64);
    }
  auto refined = [&](int ci, int cj) { return ci < 0 || cj < 0 || ci >= side || cj >= side || (*refine)[std::size_t(cj) * side + ci]; };
  auto mark_around = [&](int i, int j) {
    for (int cj = std::max(0, j - 1); cj <= std::min(side - 1, j); ++cj)
      for (int ci = std::max(0, i - 1); ci <= std::min(side - 1, i); ++ci) (*refine)[std::size_t(cj) * side + ci] = 1;
  };
  // Whether g where kink k crosses edge (i0, j0)–(i1, j1) rises above the edge's interpolation.
  auto tent_on_edge = [&](int i0, int j0, int i1, int j1, int k, bool positive_at_0) {
    const double x0 = -1 + i0 * h, y0 = -1 + j0 * h, dx = (i1 - i0) * h, dy = (j1 - j0) * h;
    double lo = 0, hi = 1;  // the side changes between lo and hi
    for (int step = 0; step < kKinkCrossingSteps; ++step) {
      const double mid = 0.5 * (lo + hi);
      ((side_of(direction(x0 + mid * dx, y0 + mid * dy), k) > 0) == positive_at_0 ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi), g = g_at(x0 + t * dx, y0 + t * dy);
    const double v0 = at(i0, j0), v1 = at(i1, j1);
    return g - ((1 - t) * v0 + t * v1) > kInterpolationMiss * std::max({v0, v1, g});
  };
  auto check_edge = [&](int i0, int j0, int i1, int j1) {
    if (!inside(i0, j0) || !inside(i1, j1)) return;
    const std::uint64_t* a = &sides[std::size_t(words) * (std::size_t(j0) * n + i0)];
    const std::uint64_t* b = &sides[std::size_t(words) * (std::size_t(j1) * n + i1)];
    bool crossed = false;
    for (int w = 0; w < words; ++w) crossed |= a[w] != b[w];
    // Not where the cells either side already get their finer vertices.
    const bool along_x = j0 == j1;
    if (!crossed || (along_x ? refined(i0, j0 - 1) && refined(i0, j0) : refined(i0 - 1, j0) && refined(i0, j0))) return;
    for (int k = 0; k < kinks; ++k) {
      const std::uint64_t bit = std::uint64_t(1) << (k % 64);
      if (((a[k / 64] ^ b[k / 64]) & bit) && tent_on_edge(i0, j0, i1, j1, k, (a[k / 64] & bit) != 0)) {
        mark_around(i0, j0);
        mark_around(i1, j1);
        return;
      }
    }
  };
  for (int j = 0; j <= last_row; ++j)
    for (int i = 0; i <= side; ++i) {
      if (i < side) check_edge(i, j, i + 1, j);
      if (j < last_row) check_edge(i, j, i, j + 1);
    }
}

// Subgrid steps across a cell: 2, a 3×3 subgrid with a margin 4× a 5×5 one's. A 5×5 subgrid
// never raised a rim cell of the stress catalogue above its corners and margin, at ~40 % of
// every image's evaluations (docs/performance.md, "Bounds" in docs/accuracy.md).
constexpr int kSubgrid = 2;
constexpr int kMirrorRing = 32;
// Golden-section steps along an edge of a cell a crest crosses (raise_along_crest): the
// bracket shrinks to 0.618^32 ≈ 2e-7 of the edge.
constexpr int kCrestSearchSteps = 32;
// The same for a narrow lobe's step: 0.618^16 ≈ 5e-4 of the edge (4e-6 of the disk on the 256
// grid), well inside the 3e-3 wide rise of the step raise_along_crest describes.
constexpr int kStepSearchSteps = 16;

// The largest value of g on [0, 1] a golden-section search finds from `start`: each step probes
// the larger side of the best point so far and keeps whichever is better, so the result is
// never below g(start) and converges on a peak near it.
template <class G>
double golden_peak(G&& g, double start, int steps) {
  constexpr double kGolden = 0.3819660112501051;  // (3 − √5) / 2
  double lo = 0, hi = 1, best_t = start, best = g(start);
  for (int k = 0; k < steps; ++k) {
    const bool left = best_t - lo > hi - best_t;
    const double t = left ? best_t - kGolden * (best_t - lo) : best_t + kGolden * (hi - best_t);
    const double v = g(t);
    if (v > best) {
      (left ? hi : lo) = best_t;
      best_t = t, best = v;
    } else {
      (left ? lo : hi) = t;
    }
  }
  return best;
}

// What depends on the grid alone, the same for every image of a resolution: computed once a
// thread and resolution (a bake alternates between two), not again per slice.
// Per vertex, row by row: its band of radius h/2 (ring_peak's), or kBeyondRim where vertex_g
// is 0 (the rim's continued values are not g). Per cell: its area inside the disk.
constexpr std::uint16_t kBeyondRim = 0xffff;  // bands reach res + 1 ≤ 1025 (max_depth ≤ 8)
struct GridGeometry {
  std::vector<std::uint16_t> band;
  std::vector<double> cell_area;
};
const GridGeometry& grid_geometry(int res) {
  thread_local GridGeometry cached[16];  // by log2(res): res ≤ 1024 (max_depth ≤ 8)
  int slot = 0;
  while ((1 << slot) < res) ++slot;
  GridGeometry& g = cached[slot];
  if (g.cell_area.empty()) {
    const int n = res + 1;
    const double h = 2.0 / res;
    g.band.assign(std::size_t(n) * n, kBeyondRim);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double px = -1 + i * h, py = -1 + j * h, r = std::sqrt(px * px + py * py);
        if (px * px + py * py < 1.0) g.band[std::size_t(j) * n + i] = static_cast<std::uint16_t>(r / (0.5 * h));
      }
    g.cell_area.resize(std::size_t(res) * res);
    for (int j = 0; j < res; ++j)
      for (int i = 0; i < res; ++i) g.cell_area[std::size_t(j) * res + i] = cell_disk_area(-1 + i * h, -1 + j * h, h);
  }
  return g;
}
}  // namespace

// 256 cells across up to depth 6, 4 per finest leaf beyond. A shallower tree bounds its leaves
// from the same image as the paper's default depth 5: with 8 cells per finest leaf (a 64 grid
// at depth 3, 32 where that resolved g) the stress catalogue at 45 slices had leaves up to 31 %
// under g (Ward–Dür αx 0.01) and 2.2 % (Strauss at 78°), the probes of leaves an
// eighth of the disk wide missing it; from 128 cells up none (docs/accuracy.md).
int EvaluationImage::resolution_for(int max_depth) { return std::max(256, 4 << max_depth); }
int EvaluationImage::coarsest_resolution_for(int max_depth) { return std::max(resolution_for(max_depth) / 2, 4 << max_depth); }

// Vertex values; outside the disk g is continued by its value at the rim point in the same
// direction, so that cells cut by the circle see the function they cover.
// A slice symmetric about y = 0 (vertex rows j and res − j are mirror images on this dyadic
// grid) evaluates the lower half and copies it.
// With `try_coarse` the image aims at half the resolution (the coarse grid), from every fourth
// vertex (the sparse grid) up: the coarse vertices are evaluated in the sparse cells the sparse
// grid does not resolve (mark_unresolved) and interpolated bilinearly in the others. Where the
// coarse grid then resolves g (resolves()) the image stays at it; otherwise the image is the full
// grid, built the same way one level up: every coarse vertex evaluated, the fine ones where the
// coarse grid does not resolve g or the sparse grid's interpolation missed it
// (mark_interpolation_misses), interpolated in the others; nothing is evaluated twice. What
// each level saves: docs/performance.md, "Image resolution".
void EvaluationImage::evaluate_vertices(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                        const std::string& label, bool mirrored, bool try_coarse) {
  const int fine = res_, n = fine + 1;
  const double h = 2.0 / fine;
  std::vector<double>& v = scratch.vertices;
  std::vector<unsigned char>& known = scratch.known;  // per vertex of the full grid: evaluated
  v.assign(std::size_t(n) * n, 0.0);
  known.assign(std::size_t(n) * n, 0);
  evaluations_ = 0;
  const int rows = mirrored ? fine / 2 + 1 : n;
  const models::Merl* table = compiler::measured_table(brdf);
  if (table) scratch.bins.assign(std::size_t(n) * n, models::MerlBin{});
  // Vertex (i, j) unless known. Only vertices within one step of a cell that meets the disk are
  // ever read (cell corners, their neighbours for the curvature, the neighbour max of measured
  // data): the corners of the square beyond radius 1 + 3 steps (of the grid being evaluated)
  // are skipped.
  auto evaluate_vertex = [&](int i, int j, int step) {
    const std::size_t at = std::size_t(j) * n + i;
    double px = -1 + i * h, py = -1 + j * h;
    const double reach = 1 + 3 * step * h;
    if (known[at] || px * px + py * py > reach * reach) return;
    pull_inside_rim(map, &px, &py);
    v[at] = table ? measured_disk_value(*table, incident, map, px, py, label, &scratch.bins[at]) : grid_value(brdf, incident, map, px, py, label);
    known[at] = 1;
    ++evaluations_;
  };
  auto fine_at = [&](int i, int j) { return v[std::size_t(j) * n + i]; };
  // Where row j of the full grid is evaluated: a mirrored slice evaluates the lower half and
  // reads the rows above from below (they are copied only once the grid is complete).
  auto stored_row = [&](int j) { return std::size_t(mirrored && j > fine / 2 ? fine - j : j); };
  auto every = [&](int step) {  // the grid of every step-th vertex, (i, j) in its own indices
    return [&, step](int i, int j) { return v[stored_row(step * j) * n + std::size_t(step) * i]; };
  };
  auto evaluate = [&](int step) {
    for (int j = 0; j < rows; j += step)
      for (int i = 0; i < n; i += step) evaluate_vertex(i, j, step);
  };
  auto mirror_rows = [&](int side) {  // side + 1 vertices a row, stored compactly
    if (mirrored)
      for (int j = side / 2 + 1; j <= side; ++j) std::copy_n(&v[std::size_t(side - j) * (side + 1)], side + 1, &v[std::size_t(j) * (side + 1)]);
  };
  std::vector<unsigned char>& vertex_known = scratch.vertex_known;  // per vertex of the kept grid
  if (try_coarse) {
    KinkPlanes planes;
    double axis[2];
    if (compiler::cross_section_axis(brdf, axis)) {
      planes.tx = axis[0], planes.ty = axis[1];
      kinks_ = compiler::cross_section_kinks(brdf, incident, -kPi / 2 + kKinkInset, kPi / 2 - kKinkInset);
      for (double psi : kinks_) {
        planes.cos_k.push_back(std::cos(psi));
        planes.sin_k.push_back(std::sin(psi));
      }
    }
    auto direction = [&](double px, double py) { return transposed_ ? disk_to_direction(map, py, px) : disk_to_direction(map, px, py); };
    auto kink_g = [&](double px, double py) {
      ++evaluations_;
      return grid_value(brdf, incident, map, px, py, label);
    };
    const int coarse = fine / 2, sparse = fine / 4;
    evaluate(4);
    const auto sparse_at = every(4);
    std::vector<unsigned char>& refine = scratch.refine;
    mark_unresolved(sparse_at, sparse, &refine);
    mark_kink_misses(sparse_at, sparse, mirrored ? sparse / 2 : sparse, 4 * h, planes, direction, kink_g, &scratch.kink_sides, &refine);
    for (int cj = 0; cj < sparse; ++cj)
      for (int ci = 0; ci < sparse; ++ci)
        if (refine[std::size_t(cj) * sparse + ci])
          for (int j = 4 * cj; j <= 4 * cj + 4 && j < rows; j += 2)
            for (int i = 4 * ci; i <= 4 * ci + 4; i += 2) evaluate_vertex(i, j, 2);
    for (int j = 0; j < rows; j += 2)  // the other coarse vertices, from their sparse cell's corners
      for (int i = 0; i < n; i += 2) {
        if (known[std::size_t(j) * n + i] || (i % 4 == 0 && j % 4 == 0)) continue;
        v[std::size_t(j) * n + i] = bilinear_from(fine_at, i, j, 4, fine);
      }
    // Gather the even vertices into a (fine/2 + 1)² grid, front to back (never overwriting
    // one not yet moved); spread them back, back to front, if the coarse grid does not do.
    vertex_known.assign(std::size_t(coarse + 1) * (coarse + 1), 0);
    for (int j = 0; j <= coarse; ++j)
      for (int i = 0; i <= coarse; ++i) {
        v[std::size_t(j) * (coarse + 1) + i] = v[std::size_t(2 * j) * n + 2 * i];
        vertex_known[std::size_t(j) * (coarse + 1) + i] = known[stored_row(2 * j) * n + 2 * i];
      }
    mirror_rows(coarse);
    if (resolves(v, coarse, mirrored)) {
      res_ = coarse;
      sparse_interpolation_ = true;
      return;
    }
    for (int j = coarse; j >= 0; --j)
      for (int i = coarse; i >= 0; --i) {
        const double g = v[std::size_t(j) * (coarse + 1) + i];
        v[std::size_t(j) * (coarse + 1) + i] = 0.0;
        v[std::size_t(2 * j) * n + 2 * i] = g;
      }
    // The same step one level up (where a coarse grid fails it is mostly over a crest or a lobe
    // squeezed against the rim, a few of its cells), with what the sparse grid's interpolation
    // would have given each coarse vertex kept to measure its miss.
    std::vector<double>& predicted = scratch.predicted;
    predicted.resize(std::size_t(coarse + 1) * (coarse + 1));
    auto spread_at = [&](int i, int j) { return v[std::size_t(2 * j) * n + 2 * i]; };  // coarse (i, j), spread out
    for (int j = 0; j <= coarse; ++j)
      for (int i = 0; i <= coarse; ++i) predicted[std::size_t(j) * (coarse + 1) + i] = bilinear_from(spread_at, i, j, 2, coarse);
    evaluate(2);
    const auto coarse_at = every(2);
    mark_unresolved(coarse_at, coarse, &refine);
    mark_interpolation_misses(coarse_at, predicted, coarse, mirrored ? coarse / 2 : coarse - 1, &refine);
    for (int cj = 0; cj < coarse; ++cj)
      for (int ci = 0; ci < coarse; ++ci)
        if (refine[std::size_t(cj) * coarse + ci])
          for (int j = 2 * cj; j <= 2 * cj + 2 && j < rows; ++j)
            for (int i = 2 * ci; i <= 2 * ci + 2; ++i) evaluate_vertex(i, j, 1);
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < n; ++i) {
        if (known[std::size_t(j) * n + i] || (i % 2 == 0 && j % 2 == 0)) continue;
        v[std::size_t(j) * n + i] = bilinear_from(fine_at, i, j, 2, fine);
      }
    mirror_rows(fine);
    vertex_known.assign(std::size_t(n) * n, 0);
    for (int j = 0; j <= fine; ++j) std::copy_n(&known[stored_row(j) * n], n, &vertex_known[std::size_t(j) * n]);
    return;
  }
  evaluate(1);
  mirror_rows(fine);
  vertex_known.assign(std::size_t(n) * n, 1);
}

// Subgrid points on a cell's edge are shared with the neighbour across it and its corners are
// vertices: each is evaluated once. Cells go row by row, so a cell finds its lower edge among
// the upper edges of the row below (shared_edge, on the subgrid's columns, valid where
// shared_edge_row names this row) and its left edge in the cell before it (left_edge).
struct EvaluationImage::SubgridEdges {
  std::vector<double>& shared_edge;
  std::vector<int>& shared_edge_row;
  double left_edge[kSubgrid + 1] = {};
  int left_edge_cell = -1;  // i + res · j of the cell whose right edge left_edge holds
};

EvaluationImage::EvaluationImage(const BrdfModel& brdf, const Dir& wo, DiskMap map, int resolution, const std::string& label,
                                 int coarsest)
    : generation_(++newest_image), res_(resolution), map_(map), vertices_(scratch.vertices), bound_(scratch.bound),
      integral_(scratch.integral) {
  const BrdfModel::Incident incident = brdf.incident(wo);  // what f computes from wo alone, once
  // A slice symmetric about x = 0 is built transposed, g(y, x) on the grid, which makes it
  // symmetric about y = 0 like the others: vertex rows, then cell rows, mirror. Its tables are
  // transposed back before anything else reads them.
  transposed_ = slice_mirrored_x(brdf, wo);
  const bool mirrored = slice_mirrored(brdf, wo) || transposed_;
  evaluate_vertices(brdf, incident, map, label, mirrored, !piecewise_constant(brdf) && 2 * coarsest == resolution);
  record_radial_peaks(brdf);
  measure_curvature(mirrored);
  allocate_levels();
  bound_cells(brdf, incident, map, label, mirrored);
  if (transposed_) transpose_level_zero();
  // Features narrower than the grid, each raising the cells it crosses.
  raise_around_points(brdf, incident, map, label);
  if (kinks_at_equal_elevation(brdf)) raise_along_equal_elevation(brdf, incident, map, label);
  if (map == DiskMap::projected) raise_grazing_band(brdf, incident, label);
  if (has_crest(brdf)) raise_along_crest(brdf, incident, map, label, true, {}, kCrestSearchSteps);
  if (cross_section_axis(brdf, nullptr)) {
    const std::vector<double> steps = cross_section_lobe_steps(brdf, incident, -kPi / 2 + kKinkInset, kPi / 2 - kKinkInset);
    if (!steps.empty()) raise_along_crest(brdf, incident, map, label, false, steps, kStepSearchSteps);
  }
  if (hugs_horizon(brdf)) raise_near_horizon(brdf, incident.wo());
  build_pyramid();
}

// Bands of h/2 over radius [0, 1 + 2h), for ring_peak: only the ring albedo of anisotropic
// models asks for it (not the axial one of parallel cylinders).
void EvaluationImage::record_radial_peaks(const BrdfModel& brdf) {
  const std::vector<double>& v = scratch.vertices;
  const bool rings_ask = brdf.anisotropic() && !compiler::cross_section_axis(brdf, nullptr);
  radial_peak_.assign(rings_ask ? std::size_t(res_ + 4) : 0, 0.0);
  if (!radial_peak_.empty()) {
    const std::vector<std::uint16_t>& band = grid_geometry(res_).band;
    for (std::size_t k = 0; k < band.size(); ++k)
      if (band[k] != kBeyondRim) radial_peak_[band[k]] = std::max(radial_peak_[band[k]], v[k]);
  }
}

void EvaluationImage::measure_curvature(bool mirrored) {
  const int n = res_ + 1;
  const std::vector<double>& v = scratch.vertices;
  // Per interior vertex, from its second differences: their sizes (the bound's margin) and how
  // far they bend down (concavity(), whether the margin can be trusted). The vertices on the
  // square's edge keep 0: every cell they corner is cut by the rim and takes its subgrid anyway.
  std::vector<double>& curvature = scratch.curvature;
  std::vector<double>& concave_at = scratch.concavity;
  curvature.assign(std::size_t(n) * n, 0.0);
  concave_at.assign(std::size_t(n) * n, 0.0);
  // A mirrored image's cells above the middle copy those below, so only vertex rows up to the
  // middle are ever read (resolves() makes the same cut; docs/performance.md).
  const int rows_read = mirrored ? res_ / 2 + 1 : res_;
  for (int j = 1; j < rows_read; ++j)
    for (int i = 1; i < res_; ++i) {
      const std::size_t k = std::size_t(j) * n + i;  // interior: every neighbour is on the grid
      const double c = v[k], dx = v[k + 1] - 2 * c + v[k - 1], dy = v[k + n] - 2 * c + v[k - n];
      curvature[k] = std::fabs(dx) + std::fabs(dy);
      concave_at[k] = bends_down(dx, dy);
    }
}

// The offsets of every level of the pyramid; level 0 zeroed for bound_cells.
void EvaluationImage::allocate_levels() {
  levels_ = 0;
  while ((res_ >> levels_) > 1) ++levels_;
  level_offset_.resize(levels_ + 1);
  std::size_t total = 0;
  for (int l = 0; l <= levels_; ++l) level_offset_[l] = total, total += std::size_t(res_ >> l) * (res_ >> l);
  bound_.assign(total, 0.0);
  integral_.assign(total, 0.0);
}

// Level 0: each cell's bound (corner max + curvature margin, or its subgrid's max where the
// corners cannot be trusted; measured data: its bins too) and integral (trapezoid rule).
void EvaluationImage::bound_cells(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                  const std::string& label, bool mirrored) {
  const bool piecewise_constant = compiler::piecewise_constant(brdf);
  const models::Merl* table = compiler::measured_table(brdf);
  const int n = res_ + 1;
  const double h = 2.0 / res_;
  const std::vector<double>& v = scratch.vertices;
  const std::vector<double>& curvature = scratch.curvature;
  const std::vector<double>& concave_at = scratch.concavity;
  auto at = [&](int i, int j) { return v[std::size_t(std::clamp(j, 0, res_)) * n + std::clamp(i, 0, res_)]; };
  const std::vector<unsigned char>& vertex_known = scratch.vertex_known;
  SubgridEdges edges{scratch.shared_edge, scratch.shared_edge_row};
  edges.shared_edge.assign(std::size_t(kSubgrid) * res_ + 1, 0.0);
  edges.shared_edge_row.assign(std::size_t(kSubgrid) * res_ + 1, -1);
  const std::vector<double>& cell_area = grid_geometry(res_).cell_area;
  for (int j = 0; j < res_; ++j) {
    if (mirrored && j >= res_ / 2) {  // cell row j mirrors row res − 1 − j
      std::copy_n(&bound_[std::size_t(res_ - 1 - j) * res_], res_, &bound_[std::size_t(j) * res_]);
      std::copy_n(&integral_[std::size_t(res_ - 1 - j) * res_], res_, &integral_[std::size_t(j) * res_]);
      continue;
    }
    for (int i = 0; i < res_; ++i) {
      const double area = cell_area[std::size_t(j) * res_ + i];
      if (!(area > 0)) continue;
      double corner_max = 0, neighbour_max = 0, curv = 0, concave = 0, sum = 0;
      bool interpolated = false;
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          const std::size_t corner = std::size_t(j + dj) * n + (i + di);  // i, j < res: on the grid
          corner_max = std::max(corner_max, v[corner]);
          sum += v[corner];
          curv = std::max(curv, curvature[corner]);
          concave = std::max(concave, concave_at[corner]);
          interpolated = interpolated || !vertex_known[corner];
        }
      if (piecewise_constant)
        for (int dj = -1; dj <= 2; ++dj)
          for (int di = -1; di <= 2; ++di) neighbour_max = std::max(neighbour_max, at(i + di, j + dj));
      const std::size_t c = std::size_t(j) * res_ + i;
      // A cell with an interpolated corner lies in a sparse cell that resolves g; the bilinear
      // interpolation is off by up to H²|g''|/8 at the sparse spacing H = 2h, which is the
      // margin itself (the second differences at its evaluated corner are half the sparse
      // ones): doubled, it keeps twice the theory.
      const double margin = (interpolated ? 2 : 1) * kCurvatureFactor * curv;
      double bound = std::max(neighbour_max, corner_max + margin);
      const bool unresolved = !piecewise_constant && kCurvatureFactor * concave > kUnresolvedCell * corner_max;
      if (area < h * h || unresolved) bound = std::max(bound, subgrid_bound(brdf, incident, map, label, i, j, curv, &edges));
      if (table) bound = std::max(bound, bin_bound(*table, i, j));
      bound_[c] = kRelativeMargin * bound;
      integral_[c] = area * 0.25 * sum;  // trapezoid rule on the part of the cell inside the disk
    }
  }
}

// A cell cut by the rim sees continued values at its outer corners, which say nothing of a peak
// just inside the rim (a grazing lobe), and an unresolved cell's corners say little of its
// crest: take the max over a 3×3 grid of its points inside the disk (edges too: a crest rising
// across the cell peaks on one), with the curvature term of that 2× finer spacing.
// Positions from the subgrid's own integer coordinates: a shared point (a vertex too) is the
// same double in every cell, inside the rim for all or none.
double EvaluationImage::subgrid_bound(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                      const std::string& label, int i, int j, double curv, SubgridEdges* edges) {
  const int n = res_ + 1;
  const double h = 2.0 / res_, step = h / kSubgrid;
  const double rim2 = rim_radius(map) * rim_radius(map);
  const std::vector<double>& v = scratch.vertices;
  const std::vector<unsigned char>& vertex_known = scratch.vertex_known;
  const bool left_known = edges->left_edge_cell == i - 1 + res_ * j;
  double m = 0;
  for (int b2 = 0; b2 <= kSubgrid; ++b2)
    for (int a2 = 0; a2 <= kSubgrid; ++a2) {
      const double px = -1 + (kSubgrid * i + a2) * step, py = -1 + (kSubgrid * j + b2) * step;
      if (px * px + py * py >= rim2) continue;
      const std::size_t column = std::size_t(kSubgrid) * i + a2;
      const int vi = i + a2 / kSubgrid, vj = j + b2 / kSubgrid;
      double g;
      if ((a2 == 0 || a2 == kSubgrid) && (b2 == 0 || b2 == kSubgrid) && vertex_known[std::size_t(vj) * n + vi]) {
        g = v[std::size_t(vj) * n + vi];  // inside the rim: the vertex itself
      } else if (b2 == 0 && edges->shared_edge_row[column] == j) {
        g = edges->shared_edge[column];
      } else if (a2 == 0 && left_known) {
        g = edges->left_edge[b2];
      } else {
        g = grid_value(brdf, incident, map, px, py, label);
        ++evaluations_;
      }
      if (b2 == kSubgrid) edges->shared_edge[column] = g, edges->shared_edge_row[column] = j + 1;
      if (a2 == kSubgrid) edges->left_edge[b2] = g;
      m = std::max(m, g);
    }
  edges->left_edge_cell = i + res_ * j;
  return m + kCurvatureFactor * curv / (kSubgrid * kSubgrid);
}

// Levels 1 and up: each cell the max bound and summed integral of its four children.
void EvaluationImage::build_pyramid() {
  for (int l = 1; l <= levels_; ++l) {
    const int side = res_ >> l, child_side = res_ >> (l - 1);
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        double m = 0, s = 0;
        for (int dy = 0; dy <= 1; ++dy)
          for (int dx = 0; dx <= 1; ++dx) {
            const std::size_t c = level_offset_[l - 1] + std::size_t(2 * y + dy) * child_side + (2 * x + dx);
            m = std::max(m, bound_[c]);
            s += integral_[c];
          }
        bound_[level_offset_[l] + std::size_t(y) * side + x] = m;
        integral_[level_offset_[l] + std::size_t(y) * side + x] = s;
      }
  }
}

// Two directions where f may peak more narrowly than any grid, whatever the vertices show: the
// mirror direction, where most lobes peak and a model may be discontinuous (Schlick's anisotropy
// at h = n, where its convention gives the sup of the nearby values), and wo itself, where
// retro-reflection peaks (Beard–Maxwell's shadowing term SO as e^(−2β/τ), a cusp about τ wide:
// τ 0.17°–0.4° left g up to 24 % over a leaf bound at 45°, on the incidence plane, a leaf side).
// The largest value at and right around each bounds the cells around it.
void EvaluationImage::raise_around_points(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                          const std::string& label) {
  for (const Dir& at : {reflect_about_normal(incident.wo()), incident.wo()}) {
    double px, py;
    direction_to_disk(map, at, &px, &py);
    pull_inside_rim(map, &px, &py);
    // The exact direction (h = n exactly at the mirror: a model's convention there holds) and
    // a tiny ring around it: a point discontinuity takes its sup along some direction of approach.
    double g = checked_disk_value(brdf, at, incident, map, label);
    for (int k = 0; k < kMirrorRing; ++k) {
      const double a = 2 * kPi * k / kMirrorRing;
      double qx = px + 1e-6 * std::cos(a), qy = py + 1e-6 * std::sin(a);
      pull_inside_rim(map, &qx, &qy);
      g = std::max(g, disk_function(brdf, incident, map, qx, qy, label));
    }
    g *= kRelativeMargin;
    evaluations_ += 1 + kMirrorRing;
    const int ci = cell_of(px), cj = cell_of(py);
    for (int j = cj - 1; j <= cj + 1; ++j)
      for (int i = ci - 1; i <= ci + 1; ++i) raise_cell(i, j, g);
  }
}

// Ashikhmin–Shirley's specular term divides by max(cos θi, cos θo), so g kinks along the ring
// cos θi = cos θo, and between slopes rising towards it from both sides the top of the tent
// lies on the ring, between the vertices: a campaign found nu 31, nv 3.1 (8 × 12 slices,
// depth 4) with g 0.8 % over a leaf bound there at 78.75°. Along the ring g is smooth, so it is
// sampled every quarter cell and each sample (with the bounds' margin) raises the cell holding it.
void EvaluationImage::raise_along_equal_elevation(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                                  const std::string& label) {
  const double radius = radius_of(incident.wo().z), h = 2.0 / res_;
  if (!(radius > 0 && radius < 1)) return;
  const int samples = std::max(16, static_cast<int>(std::ceil(2 * kPi * radius / (0.25 * h))));
  for (int k = 0; k < samples; ++k) {
    const double a = 2 * kPi * (k + 0.5) / samples, px = radius * std::cos(a), py = radius * std::sin(a);
    const double g = kRelativeMargin * disk_function(brdf, incident, map, px, py, label);
    raise_cell(cell_of(px), cell_of(py), g);
  }
  evaluations_ += std::uint64_t(samples);
}

double EvaluationImage::grid_value(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, double px,
                                   double py, const std::string& label) const {
  return transposed_ ? disk_function(brdf, incident, map, py, px, label) : disk_function(brdf, incident, map, px, py, label);
}

void EvaluationImage::transpose_level_zero() {
  // In tiles of 16 × 16: swapping along whole rows walked down a column of the other side, a
  // cache line a swap (docs/performance.md).
  auto transpose = [](auto& t, int side) {
    constexpr int kTile = 16;
    for (int j0 = 0; j0 < side; j0 += kTile)
      for (int i0 = j0; i0 < side; i0 += kTile)
        for (int j = j0; j < std::min(j0 + kTile, side); ++j)
          for (int i = std::max(i0, j + 1); i < std::min(i0 + kTile, side); ++i)
            std::swap(t[std::size_t(j) * side + i], t[std::size_t(i) * side + j]);
  };
  transpose(vertices_, res_ + 1);
  transpose(scratch.vertex_known, res_ + 1);  // for checked_integral
  transpose(bound_, res_);  // level 0 comes first
  transpose(integral_, res_);
  transposed_ = false;
}

// Measured data is constant over each bin, and a bin can be narrower than a cell: around the
// mirror direction φd is about the angle around it, so 1° bins are d·π/180 wide at disk distance
// d from it (under a 256-grid cell within d ≈ 0.45), and near the incidence plane the
// vertices read only some of them. A cell's bound is then the largest value among the bins its
// corners span — seen from outside a convex cell, angles peak at its corners — times the largest
// cos factor in the cell, at its point nearest the disk's centre. θh and θd may dip into the
// next bin inside an edge (by h²/8ρ at distance ρ from the mirror or retro direction), a bin the
// vertices beyond that edge read for the neighbour max: widening their ranges by one bin cost
// 1.7 % more trials on a table with a 2.6° lobe and 20 % noise, where 1024 probes a leaf found
// none over without it, at 45 and 90 slices.
double EvaluationImage::bin_bound(const models::Merl& table, int i, int j) const {
  const int n = res_ + 1;
  const models::MerlBin* corner[4] = {&scratch.bins[std::size_t(j) * n + i], &scratch.bins[std::size_t(j) * n + i + 1],
                                      &scratch.bins[std::size_t(j + 1) * n + i], &scratch.bins[std::size_t(j + 1) * n + i + 1]};
  int h0 = models::kMerlThetaH, h1 = 0, d0 = models::kMerlThetaD, d1 = 0, p0 = 2 * models::kMerlPhiD, p1 = -1;
  for (const models::MerlBin* b : corner) {
    h0 = std::min(h0, b->theta_h), h1 = std::max(h1, b->theta_h);
    d0 = std::min(d0, b->theta_d), d1 = std::max(d1, b->theta_d);
    p0 = std::min(p0, b->phi_d), p1 = std::max(p1, b->phi_d);
  }
  if (2 * (p1 - p0) > models::kMerlPhiD) {  // folded φd is periodic: the span may cross 180° → 0°
    p0 = 2 * models::kMerlPhiD, p1 = -1;
    for (const models::MerlBin* b : corner) {
      const int p = 2 * b->phi_d < models::kMerlPhiD ? b->phi_d + models::kMerlPhiD : b->phi_d;
      p0 = std::min(p0, p), p1 = std::max(p1, p);
    }
    if (2 * (p1 - p0) > models::kMerlPhiD) p0 = 0, p1 = models::kMerlPhiD - 1;  // around the mirror: every φd
  }
  double f = 0;
  for (int ih = h0; ih <= h1; ++ih)
    for (int id = d0; id <= d1; ++id)
      for (int p = p0; p <= p1; ++p) f = std::max(f, table.luminance_at(models::merl_offset(ih, id, p % models::kMerlPhiD)));
  const double h = 2.0 / res_, x0 = -1 + i * h, y0 = -1 + j * h;
  double nx = std::clamp(0.0, x0, x0 + h), ny = std::clamp(0.0, y0, y0 + h);
  pull_inside_rim(map_, &nx, &ny);
  return f * disk_function_value(map_, disk_to_direction(map_, nx, ny), 1.0);
}

// On the projected disk θ = asin r: a cell at radius r spans h / cos θ of polar angle (5° at
// 86° on the 256 grid, 16× the equal-area map's), and g = f, not damped by cos θ at the rim, so
// a lobe near grazing fell between the vertices and their subgrid: the 45-slice test catalogue
// had 23 probes over their leaf's bound (Ashikhmin–Shirley nv 3000 at 86°: g 3.2× it; P-F and
// HTSG up to 28 %). Beyond 60°, where the grid is coarser in θ than the equal-area one, g is also
// taken on a polar lattice, h apart along the circle and h in θ on average, the rings crowding
// quadratically towards the rim (Poulin–Fournier's shadows change within the last degree: with
// even rings 2 probes stayed over, 18 %), each lattice cell bounded like a grid cell (corner
// max, curvature margin, relative margin) and every grid cell its sector overlaps raised to
// that bound. Then none over (the catalogue at 45 slices, 64 probes a leaf, 1024 for
// Poulin–Fournier; at 90 slices, 32; 47 random materials, 128), for 1.48× the projected bake's
// evaluations and +0.7 % mean trials; the equal-area map is untouched.
void EvaluationImage::raise_grazing_band(const BrdfModel& brdf, const BrdfModel::Incident& incident, const std::string& label) {
  const double h = 2.0 / res_, t_lo = kPi / 3, t_hi = std::asin(rim_radius(map_));
  const int rings = std::max(2, static_cast<int>(std::ceil((t_hi - t_lo) / h)));
  const int spokes = static_cast<int>(std::ceil(2 * kPi / h));
  std::vector<double> g(std::size_t(rings + 1) * spokes), radius(rings + 1), cos_a(spokes + 1), sin_a(spokes + 1);
  for (int m = 0; m <= spokes; ++m) {  // the last spoke closes the circle for the cells' corners
    const double a = 2 * kPi * m / spokes;
    cos_a[m] = std::cos(a), sin_a[m] = std::sin(a);
  }
  for (int k = 0; k <= rings; ++k) {
    const double from_rim = 1.0 - double(k) / rings;  // rings crowd quadratically towards the rim
    radius[k] = std::sin(t_hi - (t_hi - t_lo) * from_rim * from_rim);
    for (int m = 0; m < spokes; ++m)
      g[std::size_t(k) * spokes + m] = disk_function(brdf, incident, map_, radius[k] * cos_a[m], radius[k] * sin_a[m], label);
  }
  evaluations_ += g.size();
  auto at = [&](int k, int m) { return g[std::size_t(k) * spokes + (m + spokes) % spokes]; };
  auto curvature = [&](int k, int m) {
    const int kc = std::clamp(k, 1, rings - 1);  // the end rings take their neighbour's
    const double c = at(kc, m);
    return std::fabs(at(kc + 1, m) - 2 * c + at(kc - 1, m)) + std::fabs(at(kc, m + 1) - 2 * c + at(kc, m - 1));
  };
  const double bulge = h * h / 8 + 1e-12;  // an arc's sagitta over a chord of h at radius ≤ 1
  for (int k = 0; k < rings; ++k)
    for (int m = 0; m < spokes; ++m) {
      double top = 0, curv = 0;
      double x_lo = 2, x_hi = -2, y_lo = 2, y_hi = -2;
      for (int dk = 0; dk <= 1; ++dk)
        for (int dm = 0; dm <= 1; ++dm) {
          top = std::max(top, at(k + dk, m + dm));
          curv = std::max(curv, curvature(k + dk, m + dm));
          const double x = radius[k + dk] * cos_a[m + dm], y = radius[k + dk] * sin_a[m + dm];
          x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
        }
      const double bound = kRelativeMargin * (top + kCurvatureFactor * curv);
      const int i0 = static_cast<int>(std::floor((x_lo - bulge + 1) / h)), i1 = static_cast<int>(std::floor((x_hi + bulge + 1) / h));
      const int j0 = static_cast<int>(std::floor((y_lo - bulge + 1) / h)), j1 = static_cast<int>(std::floor((y_hi + bulge + 1) / h));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) raise_cell(i, j, bound);
    }
}

// A lobe can live only along the horizon (Lafortune's with cz < 0: wi·c·wo > 0 where wi.z is
// small), in a band a fraction of a rim cell thick whose peak g = 2 z f falls between the rim
// cells' subgrid points: in the range-ends fuzzing 10 % over a leaf bound, and a lobe of weight
// 1810 4 200× over at cos θ 0.002. The model bounds f over a polar box
// (compiler::horizon_sup, of f cos θ on the equal-area disk, where g = 2 cos θ f); every cell
// within two of the rim is raised to that bound over the box around it, cut into layers of cos θ
// a factor kLayer apart (so that a factor of cos θ alone changes by at most that within one),
// down to cos θ 1e-9. Strauss's Fresnel and shadowing peak there too (4.4 % over at 85.5°).
void EvaluationImage::raise_near_horizon(const BrdfModel& brdf, const Dir& wo) {
  constexpr double kLayer = 1.25, kLowest = 1e-9;
  const double h = 2.0 / res_, band = 1 - 2 * h;
  auto cos_theta = [&](double r2) { return map_ == DiskMap::projected ? std::sqrt(std::max(0.0, 1 - r2)) : 1 - r2; };
  for (int j = 0; j < res_; ++j)
    for (int i = 0; i < res_; ++i) {
      const double x0 = -1 + i * h, y0 = -1 + j * h, x1 = x0 + h, y1 = y0 + h;
      const double far2 = std::max(x0 * x0, x1 * x1) + std::max(y0 * y0, y1 * y1);
      const double nx = std::clamp(0.0, x0, x1), ny = std::clamp(0.0, y0, y1), near2 = nx * nx + ny * ny;
      if (far2 < band * band || near2 >= 1) continue;
      // The cell is convex and far from the centre: its corners span its azimuths.
      double phi[4] = {std::atan2(y0, x0), std::atan2(y0, x1), std::atan2(y1, x0), std::atan2(y1, x1)};
      if (*std::max_element(phi, phi + 4) - *std::min_element(phi, phi + 4) > kPi)
        for (double& p : phi) p += p < 0 ? 2 * kPi : 0;  // the cell straddles φ = ±π
      const double phi0 = *std::min_element(phi, phi + 4), phi1 = *std::max_element(phi, phi + 4);
      auto box_bound = [&](double lo, double hi) {
        return kRelativeMargin * (map_ == DiskMap::projected ? compiler::horizon_sup(brdf, wo, phi0, phi1, lo, hi, false)
                                                             : 2 * compiler::horizon_sup(brdf, wo, phi0, phi1, lo, hi, true));
      };
      // Layer by layer from the top; a box's bound is above those of the layers it holds, so
      // once the rest of the box's is below the bound so far (the cell's own included), no
      // layer left can raise it (most cells away from a lobe's azimuth stop at once).
      const double z_lo = cos_theta(std::min(1.0, far2)), z_hi = cos_theta(near2);
      double bound = bound_[std::size_t(j) * res_ + i];
      if (!(bound > 0)) continue;
      for (double hi = z_hi;; hi /= kLayer) {
        if (box_bound(z_lo, hi) <= bound) break;
        const double lo = hi < kLowest ? z_lo : std::max(z_lo, hi / kLayer);
        bound = std::max(bound, box_bound(lo, hi));
        if (lo <= z_lo) break;
      }
      raise_cell(i, j, bound);
    }
}

int EvaluationImage::cell_of(double p) const {
  const double h = 2.0 / res_;
  return std::clamp(static_cast<int>((p + 1) / h), 0, res_ - 1);
}

void EvaluationImage::raise_cell(int i, int j, double g) {
  if (i < 0 || j < 0 || i >= res_ || j >= res_) return;
  double& b = bound_[std::size_t(j) * res_ + i];
  if (b > 0) b = std::max(b, g);  // cells outside the disk stay empty
}

// A crest (Schlick's anisotropy at small p) can pass between the vertices of a cell: where
// crest_side() of the model's crest axes changes sign along a cell edge, the crest crosses it,
// and the peak of g along that edge bounds the cells on both sides. So does the peak along
// every other edge of the cells it crosses: a crest running close beside an edge without
// crossing it lifts g there between its vertices (Ashikhmin–Shirley nu 0.03, nv 10⁶ at 41.5°:
// 16.5 % above the neighbour cell's bound near the rim). A narrow lobe's step is treated the
// same, its plane's side a factor of the product whose sign is watched: along the edge of a
// rim cell it runs almost along, Poulin–Fournier n 10⁴, spacing 10, height 0.29 at 20° rose to
// 0.0193 between vertices of 0.0081 and 0.0094, 4.5 % above the leaf's bound.
void EvaluationImage::raise_along_crest(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                        const std::string& label, bool crests, const std::vector<double>& steps,
                                        int search_steps) {
  const Dir& wo = incident.wo();
  const int n = res_ + 1;
  const double h = 2.0 / res_;
  auto vertex = [&](int i, int j, double* px, double* py) {
    *px = -1 + i * h, *py = -1 + j * h;
    pull_inside_rim(map, px, py);
  };
  double axes[compiler::kMaxCrestAxes][2];
  const int axis_count = crests ? compiler::crest_axes(brdf, axes) : 0;
  KinkPlanes planes;  // the step planes, whose sides multiply the crests' as theirs do
  double axis[2] = {1, 0};
  compiler::cross_section_axis(brdf, axis);
  planes.tx = axis[0], planes.ty = axis[1];
  for (double psi : steps) planes.cos_k.push_back(std::cos(psi)), planes.sin_k.push_back(std::sin(psi));
  auto crest = [&](double px, double py) {
    const Dir w = disk_to_direction(map, px, py);
    double r = compiler::crest_side(axes, axis_count, w, wo);
    if (planes.cos_k.empty()) return r;  // the crests' pass
    double u, z;
    cross_section_components(planes, w, &u, &z);
    for (std::size_t k = 0; k < planes.cos_k.size(); ++k) r *= kink_side(u, z, planes.cos_k[k], planes.sin_k[k]);
    return r;
  };
  std::vector<double>& side = scratch.crest_side;
  side.resize(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double px, py;
      vertex(i, j, &px, &py);
      side[std::size_t(j) * n + i] = crest(px, py);
    }
  auto crosses = [&](int i0, int j0, int i1, int j1) {
    return (side[std::size_t(j0) * n + i0] < 0) != (side[std::size_t(j1) * n + i1] < 0);
  };
  // The peak of g on the edge from vertex (i0, j0) to (i1, j1): a golden-section search that
  // always keeps the best point seen, from the crossing (found by bisection on the sign) where
  // the crest crosses, else from the middle. Where the lobe's tail falls steeply along the edge
  // g peaks off the crest's centre (Ashikhmin–Shirley nu 98, nv 10⁶: 2.7 % above g at the
  // crossing).
  auto edge_peak = [&](int i0, int j0, int i1, int j1) {
    double ax, ay, bx, by;
    vertex(i0, j0, &ax, &ay);
    vertex(i1, j1, &bx, &by);
    auto g_at = [&](double t) {
      ++evaluations_;
      return disk_function(brdf, incident, map, ax + t * (bx - ax), ay + t * (by - ay), label);
    };
    double lo = 0, hi = 1;
    if (crosses(i0, j0, i1, j1)) {
      const bool negative_at_0 = side[std::size_t(j0) * n + i0] < 0;
      for (int k = 0; k < 40; ++k) {
        const double t = 0.5 * (lo + hi);
        if ((crest(ax + t * (bx - ax), ay + t * (by - ay)) < 0) == negative_at_0) lo = t; else hi = t;
      }
    }
    return kRelativeMargin * golden_peak(g_at, 0.5 * (lo + hi), search_steps);
  };
  // A slice symmetric about y = 0 (or x = 0) searches the edges of one half, and every raise
  // is mirrored; the crossed cells are marked with their mirror images, so both halves agree.
  const bool mirror_y = slice_mirrored(brdf, wo), mirror_x = slice_mirrored_x(brdf, wo);
  auto for_cell_and_mirror = [&](int i, int j, auto&& fn) {
    fn(i, j);
    if (mirror_y) fn(i, res_ - 1 - j);
    if (mirror_x) fn(res_ - 1 - i, j);
  };
  // The cells the crest crosses (one of their edges changes sign), then every edge of theirs.
  std::vector<unsigned char>& crossed = scratch.crest_cell;
  crossed.assign(std::size_t(res_) * res_, 0);
  auto mark_one = [&](int i, int j) {
    if (i >= 0 && j >= 0 && i < res_ && j < res_) crossed[std::size_t(j) * res_ + i] = 1;
  };
  auto mark = [&](int i, int j) { for_cell_and_mirror(i, j, mark_one); };
  auto is_crossed = [&](int i, int j) { return i >= 0 && j >= 0 && i < res_ && j < res_ && crossed[std::size_t(j) * res_ + i]; };
  auto raise = [&](int i, int j, double g) { for_cell_and_mirror(i, j, [&](int a, int b) { raise_cell(a, b, g); }); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n && crosses(i, j, i + 1, j)) mark(i, j), mark(i, j - 1);  // horizontal edge: cells above and below
      if (j + 1 < n && crosses(i, j, i, j + 1)) mark(i, j), mark(i - 1, j);  // vertical edge: cells right and left
    }
  // Vertex rows (columns) up to the mirror line: horizontal edges on it are their own image,
  // vertical ones end on it.
  const int rows = mirror_y ? res_ / 2 + 1 : n, columns = mirror_x ? res_ / 2 + 1 : n;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      if (i + 1 < n && !(mirror_x && i + 1 >= columns) && (is_crossed(i, j) || is_crossed(i, j - 1))) {
        const double g = edge_peak(i, j, i + 1, j);
        raise(i, j, g), raise(i, j - 1, g);
      }
      if (j + 1 < n && !(mirror_y && j + 1 >= rows) && (is_crossed(i, j) || is_crossed(i - 1, j))) {
        const double g = edge_peak(i, j, i, j + 1);
        raise(i, j, g), raise(i - 1, j, g);
      }
    }
}

double EvaluationImage::radius_of(double z) const {
  const double c = std::clamp(z, 0.0, 1.0);
  return map_ == DiskMap::projected ? std::sqrt(1 - c * c) : std::sqrt(1 - c);
}

double EvaluationImage::vertex_g(int i, int j) const {
  const double h = 2.0 / res_, px = -1 + i * h, py = -1 + j * h;
  return px * px + py * py < 1.0 ? vertices_[std::size_t(j) * (res_ + 1) + i] : 0.0;  // not the rim's continued values
}

double EvaluationImage::ring_peak(double z, double below) const {
  check_current();
  if (radial_peak_.empty()) return 0.0;
  const double h = 2.0 / res_, rho = radius_of(z);
  // Every vertex within 1.5 h of the circle (the corners of every cell it crosses): the
  // bilinear values on it never exceed theirs.
  const auto lo = static_cast<std::size_t>(std::max(0.0, rho - 1.5 * h) / (0.5 * h));
  const std::size_t hi = std::min(radial_peak_.size() - 1, static_cast<std::size_t>((rho + 1.5 * h) / (0.5 * h)));
  double near = 0;
  for (std::size_t b = lo; b <= hi; ++b) near = std::max(near, radial_peak_[b]);
  if (near <= below) return near;
  const int points = std::max(8, static_cast<int>(std::ceil(2 * kPi * rho / (0.5 * h))));
  const double r = std::min(rho, rim_radius(map_));
  double peak = 0;
  for (int k = 0; k < points; ++k) {
    const double a = 2 * kPi * k / points;
    const double gx = (r * std::cos(a) + 1) / h, gy = (r * std::sin(a) + 1) / h;
    const int i = std::clamp(static_cast<int>(gx), 0, res_ - 1), j = std::clamp(static_cast<int>(gy), 0, res_ - 1);
    const double fx = gx - i, fy = gy - j;
    const double value = (1 - fy) * ((1 - fx) * vertex_g(i, j) + fx * vertex_g(i + 1, j)) +
                         fy * ((1 - fx) * vertex_g(i, j + 1) + fx * vertex_g(i + 1, j + 1));
    peak = std::max(peak, value);
  }
  return peak;
}

void EvaluationImage::check_current() const {
  if (generation_ != newest_image) throw std::logic_error("EvaluationImage read after a newer image was built on its thread");
}

double EvaluationImage::node_bound(int depth, int ix, int iy) const {
  check_current();
  const int l = levels_ - depth, side = res_ >> l;
  return bound_[level_offset_[l] + std::size_t(iy) * side + ix];
}

// The trapezoid rule's error hides where g changes within a cell: a lobe squeezed against the
// rim at grazing incidence is narrower than a cell, and integral() is then up to 200 % off
// (Ward α 0.01 at 79°: +28 %) while the quadrature is right. Each cell's integral is uncertain by at
// most (bound − least corner) × area; the most uncertain cells, in that order, are integrated
// on kCheckSubgrid² midpoints until what is left of the uncertainty is kCheckShare of the total
// (at most kCheckCells cells). Over Cook–Torrance m 0.03 / 0.05, Ward α 0.01 and Blinn n 10⁴ at
// 70°–85° that came within 1.5e-3 of the thorough albedo (Ward and Blinn within 8e-5), for
// 2 000–19 000 evaluations (and those of the interpolated vertices) where the thorough rule
// takes 290 000–440 000.
constexpr int kCheckSubgrid = 8, kCheckCells = 300;
constexpr double kCheckShare = 0.003;

double EvaluationImage::checked_integral(const BrdfModel& brdf, const Dir& wo, const std::string& label,
                                         std::uint64_t* evaluations) const {
  check_current();
  const BrdfModel::Incident incident = brdf.incident(wo);
  const int n = res_ + 1;
  const double h = 2.0 / res_;
  auto g_at = [&](double px, double py) {
    pull_inside_rim(map_, &px, &py);
    ++*evaluations;
    return disk_function(brdf, incident, map_, px, py, label);
  };
  // Vertices interpolated from the sparse grid evaluated (bilinear over a convex tail
  // overestimates it: ~2 % for a lobe a few coarse cells wide), the others as the image has
  // them. A fine image's come from the coarse grid, with a quarter of that error: evaluating
  // them too (up to ~40 000 a slice) changed no decision over the stress catalogue at 90 slices
  // (the same 11 thorough reruns) and made its bakes 5 % dearer (Cook–Torrance m 0.03 +37 %).
  std::vector<double> g(vertices_.begin(), vertices_.begin() + std::ptrdiff_t(n) * n);
  std::vector<unsigned char> done(scratch.vertex_known.begin(), scratch.vertex_known.begin() + std::ptrdiff_t(n) * n);
  auto vertex = [&](int i, int j) {
    const std::size_t at = std::size_t(j) * n + i;
    if (!done[at] && sparse_interpolation_) g[at] = g_at(-1 + i * h, -1 + j * h), done[at] = 1;
    return g[at];
  };
  struct Cell {
    double uncertainty, area, trapezoid;
    int i, j;
  };
  std::vector<Cell> cells;
  double total = 0, uncertain = 0;
  const std::vector<double>& cell_area = grid_geometry(res_).cell_area;
  for (int j = 0; j < res_; ++j)
    for (int i = 0; i < res_; ++i) {
      const double area = cell_area[std::size_t(j) * res_ + i];
      if (!(area > 0)) continue;
      const double c[4] = {vertex(i, j), vertex(i + 1, j), vertex(i, j + 1), vertex(i + 1, j + 1)};
      const double trapezoid = area * 0.25 * (c[0] + c[1] + c[2] + c[3]);
      const double bound = bound_[std::size_t(j) * res_ + i] / kRelativeMargin;  // the margin is no doubt about g
      const double u = std::max(0.0, bound - std::min({c[0], c[1], c[2], c[3]})) * area;
      cells.push_back({u, area, trapezoid, i, j});
      total += trapezoid, uncertain += u;
    }
  auto more_uncertain = [](const Cell& a, const Cell& b) { return a.uncertainty != b.uncertainty ? a.uncertainty > b.uncertainty : a.j != b.j ? a.j < b.j : a.i < b.i; };
  const std::size_t refined = std::min<std::size_t>(kCheckCells, cells.size());
  std::partial_sort(cells.begin(), cells.begin() + std::ptrdiff_t(refined), cells.end(), more_uncertain);
  const double step = h / kCheckSubgrid;
  for (std::size_t k = 0; k < refined && uncertain > kCheckShare * total; ++k) {
    const Cell& c = cells[k];
    double sum = 0;
    int inside = 0;
    for (int b = 0; b < kCheckSubgrid; ++b)
      for (int a = 0; a < kCheckSubgrid; ++a) {
        const double px = -1 + c.i * h + (a + 0.5) * step, py = -1 + c.j * h + (b + 0.5) * step;
        if (px * px + py * py < 1.0) sum += g_at(px, py), ++inside;
      }
    if (inside > 0) total += c.area * sum / inside - c.trapezoid;  // rim cells: the mean inside, times the exact area
    uncertain -= c.uncertainty;
  }
  return total;
}

double EvaluationImage::node_integral(int depth, int ix, int iy) const {
  check_current();
  const int l = levels_ - depth, side = res_ >> l;
  return integral_[level_offset_[l] + std::size_t(iy) * side + ix];
}

}  // namespace brdfbake::compiler
