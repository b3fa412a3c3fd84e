#include "tree/quadtree_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "brdfbake/leaf_rect.h"
#include "brdfbake/slice_half.h"
#include "brdfbake/slice_incident.h"
#include "brdfbake/random.h"
#include "albedo/albedo_quadrature.h"
#include "image/disk_geometry.h"
#include "image/evaluation_image.h"

namespace brdfbake::compiler {
namespace {

using fb::kLeafLinkBit;
constexpr int kProbesPerLeaf = 8;
constexpr int kClimbSteps = 32;           // every leaf: a short local search from the best probe
constexpr int kDenseProbesPerLeaf = 512;  // when a first probe exceeds the image's bound,
constexpr int kDenseClimbSteps = 512;     // followed by a longer search from the best one
constexpr double kProbeRaise = 1.1;       // the bound then becomes 1.1 × the largest probe
constexpr double kAlbedoCrossCheck = 0.01;   // quadrature vs image: beyond this, a thorough rerun

struct PendingNode {
  std::uint32_t index;
  int depth, ix, iy;
};

// The float a leaf stores for bound v: never below v, and with 8 significant bits (bfloat16's
// precision, steps of 0.8 % at most), so that the low 16 bits of every stored bound are zero and
// zstd squeezes them out: about half the file, mean trials within a fraction of a per cent
// (docs/performance.md). A bound that would round up
// past the largest float keeps full precision instead.
float stored_bound(double v) {
  float f = static_cast<float>(v);
  if (double(f) < v) f = std::nextafter(f, INFINITY);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  constexpr std::uint32_t kDropped = 0xffffu;
  if (!(f > 0) || !(bits & kDropped)) return f;
  const std::uint32_t up = (bits | kDropped) + 1;
  float g;
  std::memcpy(&g, &up, sizeof g);
  return std::isfinite(g) ? g : f;
}
// The leaf's rectangle: the disk part of its square, rounded outwards on the file's grid but
// never leaving the square (the squares are an exact dyadic partition on that grid; keeping
// inside them keeps the rectangles disjoint). fb::disk_rect computes it in integers, the
// rectangle fit_rect_to_disk gives in doubles to the step (a test checks every square to
// depth 9), so that the section filter can predict it exactly.
void store_rect(fb::Leaf* leaf, const PendingNode& n) {
  std::uint16_t x0, y0, w, h;
  fb::disk_rect(n.depth, std::uint32_t(n.ix), std::uint32_t(n.iy), &x0, &y0, &w, &h);
  leaf->mutate_x0(x0);
  leaf->mutate_y0(y0);
  leaf->mutate_width(w);
  leaf->mutate_height(h);
}

// The tree of *s again in breadth-first order from the root (a node's four children adjacent
// and after it): a node for which leaf_at(its old index) gives a leaf becomes that leaf and its
// old subtree is dropped; a mirror link stays one; leaves are numbered in that order. Returns
// each new leaf's old node index.
template <class LeafAt>
std::vector<std::uint32_t> copy_breadth_first(BuiltSlice* s, LeafAt&& leaf_at) {
  std::vector<fb::Node> nodes{fb::Node(0)};
  std::vector<fb::Leaf> leaves;
  std::vector<std::uint32_t> origin;
  std::deque<std::pair<std::uint32_t, std::uint32_t>> queue{{0, 0}};  // (old index, new index)
  while (!queue.empty()) {
    const auto [from, to] = queue.front();
    queue.pop_front();
    const std::uint32_t link = s->nodes[from].link();
    if (link == fb::kMirrorLink) {
      nodes[to] = fb::Node(fb::kMirrorLink);
    } else if (const fb::Leaf* leaf = leaf_at(from)) {
      nodes[to] = fb::Node(kLeafLinkBit | static_cast<std::uint32_t>(leaves.size()));
      leaves.push_back(*leaf);
      origin.push_back(from);
    } else {
      const auto first = static_cast<std::uint32_t>(nodes.size());
      nodes[to] = fb::Node(first);
      for (std::uint32_t c = 0; c < 4; ++c) {
        nodes.push_back(fb::Node(0));
        queue.push_back({link + c, first + c});
      }
    }
  }
  s->nodes = std::move(nodes);
  s->leaves = std::move(leaves);
  return origin;
}

// Σ area · bound of the stored leaves over the whole disk: a half's mirror counted too.
double whole_disk_envelope(const BuiltSlice& s) {
  double kept = 0;
  for (const fb::Leaf& l : s.leaves) kept += fb::leaf_volume(l);
  return s.half == fb::SliceHalf::whole ? kept : 2 * kept;
}

// Keeps the side of a symmetric slice's tree that `half` names and links the dropped root
// children to the mirror (fb::SliceHalf). The tree was built whole, so the kept leaves are the
// whole tree's, in the same order, and the side kept is the one whose leaves were probed (the
// first of each twin pair in breadth-first order). Sampling needs only g's symmetry: the kept
// bounds then bound the mirror image too. (The dropped side was the mirror image leaf for leaf
// anyway, by the same split tests on mirrored squares and the twins' shared bounds: the
// isotropic example materials keep exactly half their leaves.)
void keep_half(fb::SliceHalf half, BuiltSlice* s) {
  const std::uint32_t root_children = s->nodes[0].link();
  for (int c = 0; c < 4; ++c)
    if (drops_root_child(half, c)) s->nodes[root_children + c] = fb::Node(fb::kMirrorLink);
  copy_breadth_first(s, [&](std::uint32_t i) {
    const std::uint32_t link = s->nodes[i].link();
    return link & kLeafLinkBit ? &s->leaves[link & ~kLeafLinkBit] : nullptr;
  });
  s->half = half;
  s->envelope = whole_disk_envelope(*s);
}

// Merges four sibling leaves back into their parent, cheapest first, while the slice's envelope
// grows by at most settings.merge_budget of itself and stays within n_max of the integral. Exactness
// holds: the parent's bound is its children's largest, which bounds g on the parent's
// rectangle (a point of it in a child's square but outside that child's rectangle is off the
// disk, where g is 0). The split rule asks each leaf alone to accept 1/n_max of its trials, so
// it splits the disk's rim, where g is small, as finely as the peak; merging back what costs the
// envelope least removes those leaves (docs/performance.md): mostly the rim's, split to the
// depth limit because g falls to 0 there. The root stays split, and a half slice's mirror
// links stay where they are. `integral_kept`: the kept side's share of the integral.
void merge_cheap_leaves(const EvaluationImage& image, const BakeSettings& settings, double integral_kept, BuiltSlice* s) {
  const std::size_t n = s->nodes.size();
  if (!(settings.merge_budget > 0) || n < 5 || (s->nodes[0].link() & kLeafLinkBit)) return;
  std::vector<PendingNode> square(n);   // each node's square
  std::vector<std::uint32_t> parent(n, 0);
  std::vector<char> is_leaf(n, 0);
  std::vector<fb::Leaf> leaf_of(n, fb::Leaf(0, 0, 0, 0, 0.0f));
  square[0] = {0, 0, 0, 0};
  double kept = 0;
  for (std::uint32_t i = 0; i < n; ++i) {  // parents come before their children
    const std::uint32_t link = s->nodes[i].link();
    if (link == fb::kMirrorLink) continue;
    if (link & kLeafLinkBit) {
      is_leaf[i] = 1, leaf_of[i] = s->leaves[link & ~kLeafLinkBit], kept += fb::leaf_volume(leaf_of[i]);
      continue;
    }
    for (std::uint32_t c = 0; c < 4; ++c) {
      square[link + c] = {link + c, square[i].depth + 1, 2 * square[i].ix + int(c & 1), 2 * square[i].iy + int(c >> 1)};
      parent[link + c] = i;
    }
  }
  // The parent's leaf if all four children are leaves, and what merging them costs.
  auto merged = [&](std::uint32_t i, fb::Leaf* out) {
    const std::uint32_t link = s->nodes[i].link();
    float bound = 0;
    double children = 0;
    for (std::uint32_t c = 0; c < 4; ++c) {
      if (!is_leaf[link + c]) return -1.0;
      bound = std::max(bound, leaf_of[link + c].bound());
      children += fb::leaf_volume(leaf_of[link + c]);
    }
    *out = fb::Leaf(0, 0, 0, 0, 0.0f);
    store_rect(out, square[i]);
    out->mutate_bound(bound);
    return fb::leaf_volume(*out) - children;
  };
  using Candidate = std::tuple<double, std::uint32_t>;  // cost, node: ties by node, deterministic
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  fb::Leaf scratch(0, 0, 0, 0, 0.0f);
  auto offer = [&](std::uint32_t i) {
    if (i == 0 || is_leaf[i]) return;
    const double cost = merged(i, &scratch);
    if (cost >= 0) queue.push({cost, i});
  };
  for (std::uint32_t i = 1; i < n; ++i)
    if (s->nodes[i].link() != fb::kMirrorLink && !(s->nodes[i].link() & kLeafLinkBit)) offer(i);
  double left = std::min(settings.merge_budget * kept, settings.n_max * integral_kept - kept);
  while (!queue.empty()) {
    const auto [cost, i] = queue.top();
    queue.pop();
    if (!(cost <= left)) break;
    left -= cost;
    merged(i, &leaf_of[i]);
    is_leaf[i] = 1;
    offer(parent[i]);
  }
  // The tree again, a merged node a leaf, its children gone.
  const std::vector<std::uint32_t> origin = copy_breadth_first(s, [&](std::uint32_t i) { return is_leaf[i] ? &leaf_of[i] : nullptr; });
  s->leaves_over_n_max = 0;
  for (std::size_t k = 0; k < s->leaves.size(); ++k) {
    const PendingNode& q = square[origin[k]];
    if (q.depth == settings.max_depth && fb::leaf_volume(s->leaves[k]) > settings.n_max * image.node_integral(q.depth, q.ix, q.iy))
      ++s->leaves_over_n_max;
  }
  s->envelope = whole_disk_envelope(*s);
}

}  // namespace

// A value above the image's bound means the image missed something in this leaf (a peak
// between vertices, a discontinuity such as Schlick's anisotropy at h = n): the leaf is then
// probed densely, then searched locally from the best probe with a shrinking step, and bounded
// by 1.1 × the largest value seen.
double probed_bound(const BrdfModel& brdf, const BrdfModel::Incident& incident, DiskMap map, const fb::Leaf& leaf, double bound, std::uint64_t seed,
                    const std::string& label, std::uint64_t* evaluations) {
  if (!(bound > 0)) return bound;
  detail::Pcg32 rng(detail::mix64(seed));
  const double x0 = fb::leaf_x0(leaf), y0 = fb::leaf_y0(leaf), width = fb::leaf_width(leaf), height = fb::leaf_height(leaf);
  double seen = 0, best_x = 0, best_y = 0;
  auto try_point = [&](double px, double py) {
    if (px < x0 || py < y0 || px > x0 + width || py > y0 + height) return;
    if (px * px + py * py >= 1.0) return;
    const double g = disk_function(brdf, incident, map, px, py, label);
    ++*evaluations;
    if (g > seen) seen = g, best_x = px, best_y = py;
  };
  auto random_point = [&]() {
    const double px = x0 + rng.next_double() * width;
    const double py = y0 + rng.next_double() * height;
    try_point(px, py);
  };
  // Local search from the best point so far: it follows g uphill to a narrow peak or crest
  // (Schlick's anisotropy at small p) that random points step over. A compass search: the
  // eight axis and diagonal directions in turn, from the last that climbed, moving on the first
  // that does and halving the step when none does; a point outside the leaf costs its step.
  // Over the 291 366 leaves of the stress catalogue at 10 slices it comes closer to a leaf's
  // max than the random-direction climb it replaced (8 probes + 32 steps: 0.876 of the bound on
  // average, and a bound 3 % / 10 % too low caught in 36 % / 75 % of leaves, for 23 evaluations
  // a leaf; 16 probes + 48 random steps: 0.868, 35 % / 71 %, 40 evaluations).
  auto climb = [&](int steps) {
    constexpr double h = 0.70710678118654752;  // the diagonals' components
    static constexpr double kDx[8] = {1, 0, -1, 0, h, -h, -h, h}, kDy[8] = {0, 1, 0, -1, h, h, -h, -h};
    double step = 0.25 * std::max(width, height);
    for (int used = 0, from = 0; used < steps && step > 1e-9;) {
      bool climbed = false;
      for (int q = 0; q < 8 && used < steps && !climbed; ++q, ++used) {
        const int d = (from + q) % 8;
        const double before = seen;
        try_point(best_x + kDx[d] * step, best_y + kDy[d] * step);
        if (seen > before) climbed = true, from = d;
      }
      if (!climbed) step *= 0.5;
    }
  };
  for (int k = 0; k < kProbesPerLeaf; ++k) random_point();
  if (seen > 0) climb(kClimbSteps);
  if (seen <= bound) return bound;
  for (int k = 0; k < kDenseProbesPerLeaf; ++k) random_point();
  climb(kDenseClimbSteps);
  return kProbeRaise * seen;
}

float slice_theta(int t, int theta_slices) { return static_cast<float>(t * (kPi / 2) / theta_slices); }

BuiltSlice build_slice(const BrdfModel& brdf, float theta, float phi, DiskMap map, const BakeSettings& settings,
                       std::uint64_t seed, const std::string& label) {
  BuiltSlice out;
  out.theta = theta;
  out.phi = phi;
  const Dir wo = fb::slice_incident(theta, phi).wo;
  const EvaluationImage image(brdf, wo, map, EvaluationImage::resolution_for(settings.max_depth), label,
                              EvaluationImage::coarsest_resolution_for(settings.max_depth));
  const BrdfModel::Incident incident = brdf.incident(wo);
  out.evaluations = image.evaluations();
  // A slice symmetric about y = 0 (its image is, row for row) has mirror-image leaves: square
  // (depth, ix, iy) and (depth, ix, 2^depth − 1 − iy) bound the same values, so the probes of
  // whichever comes first bound both (half the probing of every isotropic slice). One
  // symmetric about x = 0 (anisotropic at φ = 90°) has them column for column.
  const bool mirrored_y = slice_mirrored(brdf, wo), mirrored_x = slice_mirrored_x(brdf, wo);
  const bool mirrored = mirrored_y || mirrored_x;
  std::unordered_map<std::uint64_t, double> probed_twin;
  auto twin_key = [&](const PendingNode& n) {
    const int last = (1 << n.depth) - 1;
    const int ix = mirrored_x ? std::min(n.ix, last - n.ix) : n.ix, iy = mirrored_y ? std::min(n.iy, last - n.iy) : n.iy;
    return std::uint64_t(n.depth) << 56 | std::uint64_t(ix) << 28 | std::uint64_t(iy);
  };

  // Top-down subdivision in breadth-first order: the four children of a node are appended
  // together, so they are adjacent and always after their parent.
  const bool black = !(image.node_bound(0, 0, 0) >= kLeastPeak);
  out.below_least_peak = black && image.node_bound(0, 0, 0) > 0;
  out.nodes.push_back(fb::Node(0));
  std::deque<PendingNode> queue{{0, 0, 0, 0}};
  while (!queue.empty()) {
    const PendingNode n = queue.front();
    queue.pop_front();
    const double size = 2.0 / (1 << n.depth);
    const double cx0 = -1 + n.ix * size, cy0 = -1 + n.iy * size;
    double fx0 = 0, fy0 = 0, fx1 = 0, fy1 = 0;
    const bool in_disk = fit_rect_to_disk(cx0, cy0, cx0 + size, cy0 + size, &fx0, &fy0, &fx1, &fy1);
    const double bound = in_disk && !black ? image.node_bound(n.depth, n.ix, n.iy) : 0.0;
    const double integral = in_disk && !black ? image.node_integral(n.depth, n.ix, n.iy) : 0.0;
    const double volume = in_disk ? (fx1 - fx0) * (fy1 - fy0) * bound : 0.0;
    const auto leaf_index = static_cast<std::uint32_t>(out.leaves.size());
    fb::Leaf leaf(0, 0, 0, 0, 0.0f);
    double safe = bound;
    // Split while a leaf of this volume would accept less than 1/n_max of its trials.
    auto too_loose = [&](double v) { return n.depth < settings.max_depth && bound > 0 && settings.n_max * integral < v; };
    const bool split_by_image = too_loose(volume);
    if (!split_by_image && in_disk) {
      store_rect(&leaf, n);
      const auto twin = mirrored ? probed_twin.find(twin_key(n)) : probed_twin.end();
      if (twin != probed_twin.end()) {
        safe = twin->second;
      } else {
        safe = probed_bound(brdf, incident, map, leaf, bound, seed ^ (std::uint64_t(leaf_index) << 20), label, &out.evaluations);
        if (mirrored) probed_twin.emplace(twin_key(n), safe);
      }
    } else if (!in_disk) {
      store_rect(&leaf, n);  // never picked (bound 0): a sliver in its square
    }
    // The test again on what would be stored (grid rectangle, rounded-up bound): a bound the
    // probes had to raise may call for the split the image did not ask for.
    const double stored = fb::leaf_area(leaf) * double(stored_bound(safe));
    if (split_by_image || too_loose(stored)) {
      const auto first = static_cast<std::uint32_t>(out.nodes.size());
      out.nodes[n.index] = fb::Node(first);
      for (int c = 0; c < 4; ++c) {
        out.nodes.push_back(fb::Node(0));
        queue.push_back({first + c, n.depth + 1, 2 * n.ix + (c & 1), 2 * n.iy + (c >> 1)});
      }
      continue;
    }
    out.nodes[n.index] = fb::Node(kLeafLinkBit | leaf_index);
    leaf.mutate_bound(stored_bound(safe));
    const double stored_volume = fb::leaf_volume(leaf);
    if (stored_volume > 0 && settings.n_max * integral < stored_volume && n.depth == settings.max_depth) ++out.leaves_over_n_max;
    out.envelope += stored_volume;
    out.leaves.push_back(leaf);
  }

  if (mirrored && !(out.nodes[0].link() & kLeafLinkBit)) keep_half(mirrored_y ? fb::SliceHalf::lower : fb::SliceHalf::left, &out);

  // The pdf's normalisation: an accurate quadrature, not the sum of the image's leaf estimates
  // (those only steer the subdivision; sampling is exact whatever their error).
  // The image's own estimate is a check on it: a lobe narrower than the first azimuth spacing
  // can pass unseen by the adaptive pass, never by the image. When they disagree by more than
  // 1 %, the quadrature is redone thoroughly (512 azimuths a ring to start with, 100× tighter),
  // unless the image's checked integral (interpolated vertices evaluated, its least certain
  // cells refined) agrees: the image's own errors had sent 69 of Cook–Torrance m 0.05's 90
  // slices and 19 of Ward α 0.01's to the thorough rule (290 000–440 000 evaluations each).
  // Over the stress catalogue and those sharp lobes, 300 reruns became 18, and the adaptive
  // albedos kept instead are within 2.6e-5 of the thorough ones (grazing Cook–Torrance).
  if (out.envelope > 0) {
    out.integral = directional_albedo(brdf, wo, false, &out.evaluations, &image);
    auto disagrees = [&](double estimate) {
      return std::fabs(out.integral - estimate) > kAlbedoCrossCheck * std::max(out.integral, estimate);
    };
    if (image_checks_albedo(brdf) && disagrees(image.integral()) &&
        disagrees(image.checked_integral(brdf, wo, label, &out.evaluations)))
      out.integral = directional_albedo(brdf, wo, true, &out.evaluations, &image);
    merge_cheap_leaves(image, settings, out.half == fb::SliceHalf::whole ? out.integral : 0.5 * out.integral, &out);
  }
  return out;
}

}  // namespace brdfbake::compiler
