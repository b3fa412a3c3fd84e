#include "quadtree_builder.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "brdfbake/random.h"
#include "albedo_quadrature.h"
#include "alias_table.h"
#include "disk_geometry.h"
#include "evaluation_image.h"

namespace brdfbake::compiler {
namespace {

constexpr std::uint32_t kLeafBit = 0x80000000u;
constexpr int kProbesPerLeaf = 16;
constexpr int kDenseProbesPerLeaf = 512;  // when a first probe exceeds the image's bound,
constexpr int kClimbSteps = 512;          // followed by a local search from the best one
constexpr double kProbeRaise = 1.1;       // the bound then becomes 1.1 × the largest probe

struct PendingNode {
  std::uint32_t index;
  int depth, ix, iy;
};

float round_up(double v) {
  float f = static_cast<float>(v);
  if (double(f) < v) f = std::nextafter(f, INFINITY);
  return f;
}
float round_down(double v) {
  float f = static_cast<float>(v);
  if (double(f) > v) f = std::nextafter(f, -INFINITY);
  return f;
}

// The leaf's fitted rectangle in float, never leaving the leaf's square (the squares are an
// exact dyadic partition; keeping inside them keeps the rectangles disjoint).
void store_rect(fb::Leaf* leaf, double cx0, double cy0, double size, double fx0, double fy0, double fx1, double fy1) {
  const float x0 = std::max(round_down(fx0), static_cast<float>(cx0));
  const float y0 = std::max(round_down(fy0), static_cast<float>(cy0));
  const float x1 = std::min(round_up(fx1), static_cast<float>(cx0 + size));
  const float y1 = std::min(round_up(fy1), static_cast<float>(cy0 + size));
  leaf->mutate_x0(x0);
  leaf->mutate_y0(y0);
  leaf->mutate_width(round_down(double(x1) - double(x0)));   // x0 + width <= x1
  leaf->mutate_height(round_down(double(y1) - double(y0)));
}

}  // namespace

float slice_theta(int t, int theta_slices) { return static_cast<float>(t * (kPi / 2) / theta_slices); }

BuiltSlice build_slice(const BrdfModel& brdf, float theta, float phi, DiskMap map, const BakeSettings& settings,
                       std::uint64_t seed, const std::string& label) {
  BuiltSlice out;
  out.theta = theta;
  out.phi = phi;
  const double st = std::sin(double(theta));
  const Dir wo{st * std::cos(double(phi)), st * std::sin(double(phi)), std::cos(double(theta))};
  const EvaluationImage image(brdf, wo, map, EvaluationImage::resolution_for(settings.max_depth), label);
  out.evaluations = image.evaluations();

  // Top-down subdivision in breadth-first order: the four children of a node are appended
  // together, so they are adjacent and always after their parent.
  std::vector<double> weights;
  out.nodes.push_back(fb::Node(0));
  std::deque<PendingNode> queue{{0, 0, 0, 0}};
  while (!queue.empty()) {
    const PendingNode n = queue.front();
    queue.pop_front();
    const double size = 2.0 / (1 << n.depth);
    const double cx0 = -1 + n.ix * size, cy0 = -1 + n.iy * size;
    double fx0 = 0, fy0 = 0, fx1 = 0, fy1 = 0;
    const bool in_disk = fit_rect_to_disk(cx0, cy0, cx0 + size, cy0 + size, &fx0, &fy0, &fx1, &fy1);
    const double bound = in_disk ? image.node_bound(n.depth, n.ix, n.iy) : 0.0;
    const double integral = in_disk ? image.node_integral(n.depth, n.ix, n.iy) : 0.0;
    const double volume = in_disk ? (fx1 - fx0) * (fy1 - fy0) * bound : 0.0;
    if (n.depth < settings.max_depth && bound > 0 && settings.n_max * integral < volume) {
      const auto first = static_cast<std::uint32_t>(out.nodes.size());
      out.nodes[n.index] = fb::Node(first);
      for (int c = 0; c < 4; ++c) {
        out.nodes.push_back(fb::Node(0));
        queue.push_back({first + c, n.depth + 1, 2 * n.ix + (c & 1), 2 * n.iy + (c >> 1)});
      }
      continue;
    }
    const auto leaf_index = static_cast<std::uint32_t>(out.leaves.size());
    out.nodes[n.index] = fb::Node(kLeafBit | leaf_index);
    fb::Leaf leaf(0, 0, 0, 0, 0, static_cast<float>(integral), 1.0f, leaf_index);
    if (in_disk) store_rect(&leaf, cx0, cy0, size, fx0, fy0, fx1, fy1);

    // Probe the stored rectangle at random points. A value above the bound means the image
    // missed something in this leaf (a peak between vertices, a discontinuity such as Schlick's
    // anisotropy at h = n): the leaf is then probed densely and bounded by 1.1 × the largest
    // value seen.
    double safe = bound;
    if (bound > 0) {
      detail::Pcg32 rng(detail::mix64(seed ^ (std::uint64_t(leaf_index) << 20)));
      double seen = 0, best_x = 0, best_y = 0;
      auto try_point = [&](double px, double py) {
        if (px < leaf.x0() || py < leaf.y0() || px > leaf.x0() + leaf.width() || py > leaf.y0() + leaf.height()) return;
        if (px * px + py * py >= 1.0) return;
        const double g = disk_function(brdf, wo, map, px, py, label);
        ++out.evaluations;
        if (g > seen) seen = g, best_x = px, best_y = py;
      };
      for (int k = 0; k < kProbesPerLeaf; ++k)
        try_point(leaf.x0() + rng.next_double() * leaf.width(), leaf.y0() + rng.next_double() * leaf.height());
      if (seen > bound) {
        for (int k = 0; k < kDenseProbesPerLeaf; ++k)
          try_point(leaf.x0() + rng.next_double() * leaf.width(), leaf.y0() + rng.next_double() * leaf.height());
        // Then climb from the best probe with a shrinking step: a narrow peak, or the sup of a
        // discontinuity approached from one side, is found far closer than random probes get.
        double step = 0.25 * std::max(leaf.width(), leaf.height());
        for (int k = 0, stale = 0; k < kClimbSteps && step > 1e-9; ++k) {
          const double before = seen;
          try_point(best_x + (2 * rng.next_double() - 1) * step, best_y + (2 * rng.next_double() - 1) * step);
          if (seen > before) {
            stale = 0;
          } else if (++stale == 16) {
            step *= 0.5, stale = 0;
          }
        }
        safe = kProbeRaise * seen;
      }
    }
    leaf.mutate_bound(round_up(safe));
    const double stored_volume = double(leaf.width()) * double(leaf.height()) * double(leaf.bound());
    if (stored_volume > 0 && settings.n_max * integral < stored_volume && n.depth == settings.max_depth) ++out.leaves_over_n_max;
    out.envelope += stored_volume;
    weights.push_back(stored_volume);
    out.leaves.push_back(leaf);
  }

  // The pdf's normalisation: an accurate quadrature, not the sum of the image's leaf estimates
  // (those only steer the subdivision; sampling is exact whatever their error).
  out.integral = out.envelope > 0 ? directional_albedo(brdf, wo, &out.evaluations) : 0.0;
  const std::vector<AliasEntry> alias = build_alias_table(weights);
  for (std::size_t i = 0; i < out.leaves.size(); ++i) {
    out.leaves[i].mutate_alias_probability(static_cast<float>(alias[i].probability));
    out.leaves[i].mutate_alias(alias[i].alias);
  }
  return out;
}

}  // namespace brdfbake::compiler
