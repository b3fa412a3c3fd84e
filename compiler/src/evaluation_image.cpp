#include "evaluation_image.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/disk_map.h"
#include "disk_geometry.h"

namespace brdfbake::compiler {
namespace {

// How far a cell's bound reaches past what its corners show. The max of a C² function over a
// cell exceeds its corner max by at most h²|f''|/8 per axis; the second differences measure
// h²|f''|, and we take twice the theory. For measured (piecewise-constant) data the max over
// the cell's neighbours is taken too, which covers a bin step within one cell of a sample. A
// relative margin absorbs the rest; the random probes of the quadtree builder check the result.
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
// g at direction wi, after the model's value has passed the checks every bake applies.
double checked_disk_value(const BrdfModel& brdf, const Dir& wi, const BrdfModel::Incident& incident, DiskMap map, const std::string& label) {
  const double f = brdf.eval_luminance(wi, incident);
  if (!(f >= 0) || !std::isfinite(f)) bad_value(label, wi, incident.wo(), f);
  return disk_function_value(map, wi, f);
}
}  // namespace

double disk_function(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, double px, double py, const std::string& label) {
  return checked_disk_value(brdf, disk_to_direction(map, px, py), incident, map, label);
}

namespace {
// Scratch reused by every image a thread builds: slices are built back to back, and fresh
// multi-megabyte vectors per slice cost more in page faults than the evaluations.
struct Scratch {
  std::vector<double> vertices, curvature, bound, integral, ridge_side;
};
thread_local Scratch scratch;
// Vertices outside the disk take the value just inside the rim in their direction (exactly
// at the rim z = 0 and every model returns 0, which would hide the value next to it).
constexpr double kRimRadius = 1.0 - 1e-7;
void pull_inside_rim(double* px, double* py) {
  const double r2 = *px * *px + *py * *py;
  if (r2 > kRimRadius * kRimRadius) {
    const double k = kRimRadius / std::sqrt(r2);
    *px *= k, *py *= k;
  }
}
constexpr int kRimSubgrid = 4;
constexpr int kMirrorRing = 32;
}  // namespace

// At least 8 cells across a finest leaf for shallow trees, 256 cells from depth 5 (the paper's
// default) on, 4 per finest leaf beyond.
int EvaluationImage::resolution_for(int max_depth) { return max_depth < 5 ? 8 << max_depth : std::max(256, 4 << max_depth); }

EvaluationImage::EvaluationImage(const BrdfModel& brdf, const Dir& wo, DiskMap map, int resolution, const std::string& label)
    : res_(resolution), map_(map), vertices_(scratch.vertices), bound_(scratch.bound), integral_(scratch.integral) {
  const int n = res_ + 1;
  const double h = 2.0 / res_;
  const bool piecewise_constant = brdf.piecewise_constant();
  const BrdfModel::Incident incident = brdf.incident(wo);  // what f computes from wo alone, once
  // Vertex values; outside the disk g is continued by its value at the rim point in the same
  // direction, so that cells cut by the circle see the function they cover.
  // A slice symmetric about y = 0 (vertex rows j and res − j are mirror images on this
  // dyadic grid) evaluates the lower half and copies it: rows, and the cells' bounds below.
  const bool mirrored = slice_mirrored(brdf, wo);
  const int rows = mirrored ? res_ / 2 + 1 : n;
  // Only vertices within one step of a cell that meets the disk are ever read (cell corners,
  // their neighbours for the curvature, the neighbour max of measured data): the corners of
  // the square beyond radius 1 + 3h are skipped.
  const double reach2 = (1 + 3 * h) * (1 + 3 * h);
  std::vector<double>& v = scratch.vertices;
  v.assign(std::size_t(n) * n, 0.0);
  evaluations_ = 0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < n; ++i) {
      double px = -1 + i * h, py = -1 + j * h;
      if (px * px + py * py > reach2) continue;
      pull_inside_rim(&px, &py);
      v[std::size_t(j) * n + i] = disk_function(brdf, incident, map, px, py, label);
      ++evaluations_;
    }
  }
  for (int j = rows; j < n; ++j) std::copy_n(&v[std::size_t(res_ - j) * n], n, &v[std::size_t(j) * n]);
  // Bands of h/2 over radius [0, 1 + 2h), for ring_peak: only the albedo of anisotropic
  // models asks for it.
  radial_peak_.assign(brdf.anisotropic() ? std::size_t(res_ + 4) : 0, 0.0);
  for (int j = 0; j < n && !radial_peak_.empty(); ++j)
    for (int i = 0; i < n; ++i) {
      const double px = -1 + i * h, py = -1 + j * h, r = std::sqrt(px * px + py * py);
      const auto band = static_cast<std::size_t>(r / (0.5 * h));
      if (band < radial_peak_.size()) radial_peak_[band] = std::max(radial_peak_[band], vertex_g(i, j));
    }
  auto rim_cell_bound = [&](double x0, double y0, double curv) {
    // A cell cut by the rim sees continued values at its outer corners, which say nothing of
    // a peak just inside the rim (a grazing lobe): take the max over a 4×4 grid of its points
    // inside the disk, with the curvature term of that 4× finer spacing.
    double m = 0;
    for (int b2 = 0; b2 < kRimSubgrid; ++b2)
      for (int a2 = 0; a2 < kRimSubgrid; ++a2) {
        const double px = x0 + (a2 + 0.5) * h / kRimSubgrid, py = y0 + (b2 + 0.5) * h / kRimSubgrid;
        if (px * px + py * py >= kRimRadius * kRimRadius) continue;
        m = std::max(m, disk_function(brdf, incident, map, px, py, label));
        ++evaluations_;
      }
    return m + kCurvatureFactor * curv / (kRimSubgrid * kRimSubgrid);
  };
  auto at = [&](int i, int j) { return v[std::size_t(std::clamp(j, 0, res_)) * n + std::clamp(i, 0, res_)]; };

  std::vector<double>& curvature = scratch.curvature;
  curvature.assign(std::size_t(n) * n, 0.0);
  for (int j = 1; j < res_; ++j)
    for (int i = 1; i < res_; ++i) {
      const double c = at(i, j);
      curvature[std::size_t(j) * n + i] =
          std::fabs(at(i + 1, j) - 2 * c + at(i - 1, j)) + std::fabs(at(i, j + 1) - 2 * c + at(i, j - 1));
    }

  levels_ = 0;
  while ((res_ >> levels_) > 1) ++levels_;
  level_offset_.resize(levels_ + 1);
  std::size_t total = 0;
  for (int l = 0; l <= levels_; ++l) level_offset_[l] = total, total += std::size_t(res_ >> l) * (res_ >> l);
  bound_.assign(total, 0.0);
  integral_.assign(total, 0.0);

  for (int j = 0; j < res_; ++j) {
    if (mirrored && j >= res_ / 2) {  // cell row j mirrors row res − 1 − j
      std::copy_n(&bound_[std::size_t(res_ - 1 - j) * res_], res_, &bound_[std::size_t(j) * res_]);
      std::copy_n(&integral_[std::size_t(res_ - 1 - j) * res_], res_, &integral_[std::size_t(j) * res_]);
      continue;
    }
    for (int i = 0; i < res_; ++i) {
      const double x0 = -1 + i * h, y0 = -1 + j * h;
      const double area = cell_disk_area(x0, y0, h);
      if (!(area > 0)) continue;
      double corner_max = 0, neighbour_max = 0, curv = 0, sum = 0;
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          corner_max = std::max(corner_max, at(i + di, j + dj));
          sum += at(i + di, j + dj);
          curv = std::max(curv, curvature[std::size_t(std::min(j + dj, res_)) * n + std::min(i + di, res_)]);
        }
      if (piecewise_constant)
        for (int dj = -1; dj <= 2; ++dj)
          for (int di = -1; di <= 2; ++di) neighbour_max = std::max(neighbour_max, at(i + di, j + dj));
      const std::size_t c = std::size_t(j) * res_ + i;
      double bound = std::max(neighbour_max, corner_max + kCurvatureFactor * curv);
      if (area < h * h) bound = std::max(bound, rim_cell_bound(x0, y0, curv));
      bound_[c] = kRelativeMargin * bound;
      integral_[c] = area * 0.25 * sum;  // trapezoid rule on the part of the cell inside the disk
    }
  }
  raise_around_mirror(brdf, incident, map, label);
  if (brdf.has_ridge()) raise_along_ridge(brdf, incident, map, label);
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

// The mirror direction is where most lobes peak, and where a model may be discontinuous
// (Schlick's anisotropy at h = n, where its convention gives the sup of the nearby values): the
// largest value at and right around it bounds the cells around it, whatever the vertices show.
void EvaluationImage::raise_around_mirror(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                          const std::string& label) {
  const Dir mirror = reflect_about_normal(incident.wo());
  double px, py;
  direction_to_disk(map, mirror, &px, &py);
  pull_inside_rim(&px, &py);
  // The exact mirror direction (h = n exactly: a model's convention there holds) and a tiny
  // ring around it: a point discontinuity takes its sup along some direction of approach.
  double g = checked_disk_value(brdf, mirror, incident, map, label);
  for (int k = 0; k < kMirrorRing; ++k) {
    const double a = 2 * kPi * k / kMirrorRing;
    double qx = px + 1e-6 * std::cos(a), qy = py + 1e-6 * std::sin(a);
    pull_inside_rim(&qx, &qy);
    g = std::max(g, disk_function(brdf, incident, map, qx, qy, label));
  }
  g *= kRelativeMargin;
  evaluations_ += 1 + kMirrorRing;
  const double h = 2.0 / res_;
  const int ci = std::clamp(static_cast<int>((px + 1) / h), 0, res_ - 1), cj = std::clamp(static_cast<int>((py + 1) / h), 0, res_ - 1);
  for (int j = cj - 1; j <= cj + 1; ++j)
    for (int i = ci - 1; i <= ci + 1; ++i) raise_cell(i, j, g);
}

void EvaluationImage::raise_cell(int i, int j, double g) {
  if (i < 0 || j < 0 || i >= res_ || j >= res_) return;
  double& b = bound_[std::size_t(j) * res_ + i];
  if (b > 0) b = std::max(b, g);  // cells outside the disk stay empty
}

// A ridge (Schlick's anisotropy at small p) can pass between the vertices of a cell: where
// ridge() changes sign along a cell edge, its crossing is found by bisection and g there
// (on the ridge's crest) bounds the cells on both sides of that edge.
void EvaluationImage::raise_along_ridge(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map,
                                        const std::string& label) {
  const Dir& wo = incident.wo();
  const int n = res_ + 1;
  const double h = 2.0 / res_;
  auto vertex = [&](int i, int j, double* px, double* py) {
    *px = -1 + i * h, *py = -1 + j * h;
    pull_inside_rim(px, py);
  };
  std::vector<double>& side = scratch.ridge_side;
  side.resize(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double px, py;
      vertex(i, j, &px, &py);
      side[std::size_t(j) * n + i] = brdf.ridge(disk_to_direction(map, px, py), wo);
    }
  auto crest = [&](int i0, int j0, int i1, int j1) {
    double ax, ay, bx, by;
    vertex(i0, j0, &ax, &ay);
    vertex(i1, j1, &bx, &by);
    double sa = side[std::size_t(j0) * n + i0];
    for (int k = 0; k < 40; ++k) {
      const double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
      const double sm = brdf.ridge(disk_to_direction(map, mx, my), wo);
      if ((sm < 0) == (sa < 0)) ax = mx, ay = my, sa = sm; else bx = mx, by = my;
    }
    ++evaluations_;
    return kRelativeMargin * disk_function(brdf, incident, map, 0.5 * (ax + bx), 0.5 * (ay + by), label);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double s0 = side[std::size_t(j) * n + i];
      if (i + 1 < n && (s0 < 0) != (side[std::size_t(j) * n + i + 1] < 0)) {  // horizontal edge
        const double g = crest(i, j, i + 1, j);
        raise_cell(i, j, g), raise_cell(i, j - 1, g);
      }
      if (j + 1 < n && (s0 < 0) != (side[std::size_t(j + 1) * n + i] < 0)) {  // vertical edge
        const double g = crest(i, j, i, j + 1);
        raise_cell(i, j, g), raise_cell(i - 1, j, g);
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
  const double r = std::min(rho, kRimRadius);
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

double EvaluationImage::node_bound(int depth, int ix, int iy) const {
  const int l = levels_ - depth, side = res_ >> l;
  return bound_[level_offset_[l] + std::size_t(iy) * side + ix];
}

double EvaluationImage::node_integral(int depth, int ix, int iy) const {
  const int l = levels_ - depth, side = res_ >> l;
  return integral_[level_offset_[l] + std::size_t(iy) * side + ix];
}

}  // namespace brdfbake::compiler
