// The evaluation image: a slice whose g the coarse grid resolves keeps it (its vertices
// interpolated where a sparser grid resolves g); one with a lobe about as narrow as the coarse
// spacing is refined to the fine grid, evaluated where the coarse one does not resolve g
// (compared with the fine image through copies of the node tables: an older image of the
// thread cannot be read). Either way a node's bound covers g over its square, also
// across a crest narrower than a cell of the fine grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "brdfbake/random.h"
#include "image/evaluation_image.h"
#include "model/bake_model.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr int kDepth = 5;
constexpr const char* kThinCrest =
    R"({"name": "m", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})";

struct Slice {
  std::unique_ptr<const ParsedMaterial> material;
  Dir wo;
  const BrdfModel& brdf() const { return material->brdf; }
  DiskMap map() const { return material->spec.disk_map; }
};
Slice make_slice(const char* entry, double theta_deg, double phi_deg) { return {parse_material(entry), incident_dir(theta_deg, phi_deg)}; }

compiler::EvaluationImage adaptive_image(const Slice& s) {
  return compiler::EvaluationImage(s.brdf(), s.wo, s.map(), compiler::EvaluationImage::resolution_for(kDepth), "m",
                                   compiler::EvaluationImage::coarsest_resolution_for(kDepth));
}

// Bounds and integrals of the finest nodes, copied out: an image's tables are thread-local
// scratch that the next image built reuses, so two images are compared through these.
struct Nodes {
  std::vector<double> bound, integral;
  std::uint64_t evaluations = 0;
  int resolution = 0;
};
Nodes nodes_of(const compiler::EvaluationImage& image) {
  Nodes n;
  for (int iy = 0; iy < (1 << kDepth); ++iy)
    for (int ix = 0; ix < (1 << kDepth); ++ix) {
      n.bound.push_back(image.node_bound(kDepth, ix, iy));
      n.integral.push_back(image.node_integral(kDepth, ix, iy));
    }
  n.evaluations = image.evaluations(), n.resolution = image.resolution();
  return n;
}

// Where the sparse grid (every fourth vertex) resolves g the coarse vertices are interpolated
// rather than evaluated: the image keeps the coarse resolution with fewer evaluations than the
// coarse image built directly; against that image its integral is within 1e-3 (measured:
// ≤ 4.8e-4; interpolated values 3 % low fail it), each node's within 5 % (≤ 3.0 %), its bounds
// no looser than 2 % over all (≤ 1.2 %), and every node's bound covers g at 64 points of it.
TEST(EvaluationImage, StaysOnTheCoarseGridWhereItResolvesTheSlice) {
  const int fine = compiler::EvaluationImage::resolution_for(kDepth), coarse = compiler::EvaluationImage::coarsest_resolution_for(kDepth);
  ASSERT_EQ(2 * coarse, fine);
  for (const char* material : {R"({"name": "m", "model": "lambert", "params": {"albedo": 0.5}})",
                               R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.8, "n": 20}})",
                               R"({"name": "m", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.2}})"}) {
    for (double theta : {0.0, 40.0, 60.0}) {
      const std::string what = std::string(material) + " θ " + std::to_string(theta);
      const Slice s = make_slice(material, theta, 30);
      const Nodes direct = nodes_of(compiler::EvaluationImage(s.brdf(), s.wo, s.map(), coarse, "m"));
      const compiler::EvaluationImage image = adaptive_image(s);  // built last: the one readable
      EXPECT_EQ(image.resolution(), coarse) << what;
      EXPECT_LT(double(image.evaluations()), 0.8 * double(direct.evaluations)) << what;
      const BrdfModel::Incident incident = s.brdf().incident(s.wo);
      const int side = 1 << kDepth;
      const double size = 2.0 / side;
      double volume = 0, direct_volume = 0, worst = 0, total = 0, direct_total = 0;
      for (int iy = 0; iy < side; ++iy)
        for (int ix = 0; ix < side; ++ix) {
          const std::size_t k = std::size_t(iy) * side + ix;
          total += image.node_integral(kDepth, ix, iy), direct_total += direct.integral[k];
          if (direct.integral[k] > 0) worst = std::max(worst, std::fabs(image.node_integral(kDepth, ix, iy) / direct.integral[k] - 1));
          const double bound = image.node_bound(kDepth, ix, iy);
          volume += bound, direct_volume += direct.bound[k];
          for (int b = 0; b < 8; ++b)
            for (int a = 0; a < 8; ++a) {
              const double px = -1 + (ix + (a + 0.5) / 8) * size, py = -1 + (iy + (b + 0.5) / 8) * size;
              if (px * px + py * py >= 1) continue;
              ASSERT_LE(compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m"), bound) << what << " node " << ix << ", " << iy;
            }
        }
      EXPECT_LT(volume, 1.02 * direct_volume) << what;
      EXPECT_NEAR(total, direct_total, 1e-3 * direct_total) << what;
      EXPECT_LT(worst, 0.05) << what;
      EXPECT_GT(worst, 0.0) << what << ": no vertex was interpolated";
    }
  }
}

// Largest g over node (ix, iy) at the finest depth, on a (scan + 1)² grid of its points.
double node_peak(const Slice& s, int ix, int iy, int scan, int depth = kDepth) {
  const BrdfModel::Incident incident = s.brdf().incident(s.wo);
  const double size = 2.0 / (1 << depth);
  double peak = 0;
  for (int j = 0; j <= scan; ++j)
    for (int i = 0; i <= scan; ++i) {
      const double px = -1 + (ix + double(i) / scan) * size, py = -1 + (iy + double(j) / scan) * size;
      if (px * px + py * py < 1) peak = std::max(peak, compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m"));
    }
  return peak;
}

// A lobe as narrow as the coarse spacing, or a crest, refines the image to the fine grid, whose
// vertices are evaluated where the coarse grid does not resolve g or the sparse grid's
// interpolation missed it, and interpolated elsewhere: fewer evaluations than the fine image
// built directly (measured: 0.39× and 0.45×), its integral within 1e-3 of that image's (3.3e-5,
// 1.0e-5), its bounds no looser than 1 % over all (+0.001 %), and every node's bound covering g
// on a 33² grid of the node. Among them, the thin crest's node (13, 24): at 38°, φ 67.5° it runs
// between two columns of the coarse grid, where no coarse vertex bends and only the
// interpolation miss shows it; without that, the node's bound was 6.7 % under g there.
TEST(EvaluationImage, RefinesTheGridWhereALobeIsAsNarrowAsItsSpacing) {
  const int fine = compiler::EvaluationImage::resolution_for(kDepth), side = 1 << kDepth;
  struct Case {
    const char* material;
    double theta, phi;
  };
  for (const Case& c : {Case{R"({"name": "m", "model": "blinn", "params": {"kd": 0.2, "ks": 0.8, "n": 10000}})", 40, 30},
                        Case{kThinCrest, 38, 67.5}}) {
    const Slice s = make_slice(c.material, c.theta, c.phi);
    const Nodes direct = nodes_of(compiler::EvaluationImage(s.brdf(), s.wo, s.map(), fine, "m"));
    const Nodes image = nodes_of(adaptive_image(s));
    EXPECT_EQ(image.resolution, fine) << c.material;
    EXPECT_LT(double(image.evaluations), 0.7 * double(direct.evaluations)) << c.material;
    double volume = 0, direct_volume = 0, total = 0, direct_total = 0;
    for (int iy = 0; iy < side; ++iy)
      for (int ix = 0; ix < side; ++ix) {
        const std::size_t k = std::size_t(iy) * side + ix;
        volume += image.bound[k], direct_volume += direct.bound[k];
        total += image.integral[k], direct_total += direct.integral[k];
        if (image.bound[k] > 0) {
          ASSERT_GE(image.bound[k], node_peak(s, ix, iy, 32)) << c.material << " node " << ix << ", " << iy;
        }
      }
    EXPECT_LT(volume, 1.01 * direct_volume) << c.material;
    EXPECT_NEAR(total, direct_total, 1e-3 * direct_total) << c.material;
  }
}

TEST(EvaluationImage, BoundsACrestNarrowerThanACell) {
  // Ward–Dür αx 0.01, αy 0.3 at 84°, φ 67.5° (a slice of a 90 × 5 bake): near (−0.285, −0.375)
  // the crest is 1.5 cells of the 256 grid wide and its crest 35 % above the vertices beside
  // it. Corner max plus curvature margin bounded node (11, 10) by 19.59; g reaches 20.80.
  const Slice s = make_slice(kThinCrest, 84, 67.5);
  const compiler::EvaluationImage image = adaptive_image(s);
  for (int iy = 9; iy <= 11; ++iy)
    for (int ix = 10; ix <= 12; ++ix) {
      const double peak = node_peak(s, ix, iy, 400);
      EXPECT_GE(image.node_bound(kDepth, ix, iy), peak) << "node " << ix << ", " << iy;
      if (ix == 11 && iy == 10) {
        EXPECT_GT(peak, 20.5) << "the scan no longer crosses the crest";
      }
    }
}

// A crest can run close beside a cell edge without crossing it: Ashikhmin–Shirley nu 0.03, nv 10⁶
// at 41.5°, φ 45° (a slice of a 13-elevation bake, found by a random campaign) has its crest
// h.y = 0 just above the edge y = −0.46875 near the rim, where g on that edge rose between its
// vertices to 16.5 % over the bound of cell (240, 67) below it, which the crest does not cross.
// The edges of every cell the crest crosses are searched too.
TEST(EvaluationImage, BoundsACellBesideACrestItDoesNotCross) {
  const Slice s = make_slice(R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0.837, "rs": 0.98, "nu": 0.0297, "nv": 1000000}})",
                             6 * 90.0 / 13, 45);
  const compiler::EvaluationImage image = adaptive_image(s);
  ASSERT_EQ(image.resolution(), 256);
  for (int j = 65; j <= 70; ++j)
    for (int i = 237; i <= 243; ++i) {
      const double bound = image.node_bound(8, i, j);
      if (bound > 0) {
        EXPECT_GE(bound, node_peak(s, i, j, 128, 8)) << "cell " << i << ", " << j;
      }
    }
}

// On the projected disk θ = asin r squeezes grazing directions against the rim: Ashikhmin–Shirley
// with nu 10, nv 3000 at 86°, φ 90° has its lobe near (−0.125, −0.989), where a 256-grid cell
// spans 5° of θ; the vertices and their subgrid alone bounded node (14, 0) by 128 where g
// reaches 375 (nodes 13 and 15: 4× and 4 % under). The polar lattice over the band beyond 60°.
TEST(EvaluationImage, BoundsAGrazingLobeOnTheProjectedDisk) {
  const Slice s = make_slice(
      R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0.1, "rs": 0.5, "nu": 10, "nv": 3000}, "disk_map": "projected"})", 86, 90);
  ASSERT_EQ(s.map(), DiskMap::projected);
  const compiler::EvaluationImage image = adaptive_image(s);
  for (int ix = 12; ix <= 16; ++ix) {
    const double peak = node_peak(s, ix, 0, 400);
    EXPECT_GE(image.node_bound(kDepth, ix, 0), peak) << "node " << ix << ", 0";
  }
}

// Strauss's Fresnel term rises to 1 and its shadowing falls to 0 within the last degree of the
// light's angle: g peaks within ~0.15° of the horizon, between the rim cells' subgrid points
// (smoothness 0.95, metalness 0.89 at 85.5°, a campaign material: 4.4 % over a leaf's bound
// by the mirror azimuth). The rim cells take the model's bound over polar boxes (horizon_sup).
TEST(EvaluationImage, BoundsStraussPeakAgainstTheHorizon) {
  const Slice s = make_slice(R"({"name": "m", "model": "strauss", "params": {"color": 0, "smoothness": 0.945, "metalness": 0.887}})", 85.5, 0);
  const compiler::EvaluationImage image = adaptive_image(s);
  const int res = image.resolution(), depth = res == 256 ? 8 : 7;
  for (int j = res / 2 - 4; j < res / 2 + 4; ++j)
    for (int i = 0; i < 2; ++i) {
      const double bound = image.node_bound(depth, i, j);
      if (bound > 0) {
        EXPECT_GE(bound, node_peak(s, i, j, 256, depth)) << "cell " << i << ", " << j;
      }
    }
}

// The projected disk's rim sits at cos θ ≈ 2e-7 (radius 1 − 2e-14), as the equal-area one's: at
// radius 1 − 1e-7 (cos θ 4.5e-4) the last 0.026° went unseen, where a Poulin–Fournier surface's
// shadows still change. At 83.1° (a slice of a 13-elevation bake) g at radius 1 − 5e-9 (cos θ
// 1e-4) was up to 1.19× the bound of its node along the rim; every node the rim crosses now
// covers g on arcs at radii 1 − 5e-9 and 1 − 1e-12 (fails with the old rim).
TEST(EvaluationImage, BoundsTheProjectedDisksLastHundredthOfADegree) {
  const Slice s = make_slice(
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0, "ks": 0.57, "n": 35, "spacing": 7.95, "height": 0.905}, "disk_map": "projected"})",
      83.08, 90);
  ASSERT_EQ(s.map(), DiskMap::projected);
  const compiler::EvaluationImage image = adaptive_image(s);
  const BrdfModel::Incident incident = s.brdf().incident(s.wo);
  const int side = 1 << kDepth;
  for (const double r : {1 - 5e-9, 1 - 1e-12})
    for (int k = 0; k < 4096; ++k) {
      const double a = 2 * kPi * (k + 0.5) / 4096, px = r * std::cos(a), py = r * std::sin(a);
      const int ix = std::min(side - 1, static_cast<int>((px + 1) / 2 * side)), iy = std::min(side - 1, static_cast<int>((py + 1) / 2 * side));
      const double g = compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m");
      ASSERT_LE(g, image.node_bound(kDepth, ix, iy)) << "radius " << r << " azimuth " << a << " node " << ix << ", " << iy;
    }
}

// Asserts that g never exceeds the bound of the depth-kDepth node holding it over the grid of
// (na + 1) × (nb + 1) points on [x0, x1] × [y0, y1]; returns the largest g seen.
double expect_nodes_bound(const Slice& s, const compiler::EvaluationImage& image, double x0, double x1, int na, double y0,
                          double y1, int nb) {
  const BrdfModel::Incident incident = s.brdf().incident(s.wo);
  const int side = 1 << kDepth;
  double top = 0;
  for (int a = 0; a <= na; ++a)
    for (int b = 0; b <= nb; ++b) {
      const double px = x0 + (x1 - x0) * a / na, py = y0 + (y1 - y0) * b / nb;
      const int ix = std::min(side - 1, static_cast<int>((px + 1) / 2 * side)), iy = std::min(side - 1, static_cast<int>((py + 1) / 2 * side));
      const double g = compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m");
      top = std::max(top, g);
      EXPECT_LE(g, image.node_bound(kDepth, ix, iy)) << "at " << px << ", " << py << " node " << ix << ", " << iy;
      if (g > image.node_bound(kDepth, ix, iy)) return top;  // one report is enough
    }
  return top;
}

// Poulin–Fournier kinks along planes through the cylinders' axis, and where two rising slopes
// meet there it peaks in a tent: here 12 % above the sparse grid, whose rows at y = 0 and
// 0.031 both lie beside it, so the coarse and fine vertices interpolated from them flattened
// it (2 % over a leaf bound). Every cell along the tent must bound it.
TEST(EvaluationImage, BoundsATentAlongAKinkBetweenTheSparseGridsRows) {
  const Slice s = make_slice(
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.5, "ks": 0.5, "n": 222, "spacing": 0.014, "height": 0.88}})",
      1, 90);
  const compiler::EvaluationImage image = adaptive_image(s);
  EXPECT_GT(expect_nodes_bound(s, image, -0.25, 0.25, 64, 0, 0.03, 240), 1.9);  // the tent is there: 1.73 on either side
}

// A Poulin–Fournier lobe narrower than the grids (n 10⁴) steps where its centre crosses an end
// of the lit arc, a line of constant ψ: at 20° one runs almost along the edge y = 0.9375 near
// the rim and crosses it twice within a cell, where g rose to 0.0193 between vertices of
// 0.0081 and 0.0094 (4.5 % over a leaf bound; a campaign finding). Every node must bound it.
TEST(EvaluationImage, BoundsANarrowLobesStepAlongAnEndOfItsArc) {
  const Slice s = make_slice(
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.5, "ks": 0.5, "n": 10000, "spacing": 10, "height": 0.29}})",
      20, 0);
  const compiler::EvaluationImage image = adaptive_image(s);
  EXPECT_GT(expect_nodes_bound(s, image, -0.3125, -0.3047, 400, 0.9375, 0.9385, 40), 0.019);  // the step's bump is there
}

// Two images of one thread share its scratch: the older one refuses to be read rather than
// answer with the newer one's tables (which once made two comparisons here compare an image
// with itself).
TEST(EvaluationImage, AnOlderImageOfTheThreadRefusesToBeRead) {
  const Slice s = make_slice(R"({"name": "m", "model": "lambert", "params": {"albedo": 0.5}})", 30, 0);
  const compiler::EvaluationImage older(s.brdf(), s.wo, s.map(), 64, "m");
  const compiler::EvaluationImage newer(s.brdf(), s.wo, s.map(), 128, "m");
  EXPECT_THROW(older.node_integral(0, 0, 0), std::logic_error);
  EXPECT_THROW(older.node_bound(0, 0, 0), std::logic_error);
  EXPECT_GT(newer.node_integral(0, 0, 0), 0.0);
}


// A slice at φ = 90° (wo.x = 0) of a model unchanged by the y mirror is symmetric about x = 0:
// its image is built transposed from one half. Against the same slice with wo.x = 1e-300 (f the
// same to the last bit, no symmetry used): the same node bounds and integrals within rounding
// and fewer than 0.65× the evaluations (0.8× with a crest on the mirror line). Every such
// model's f is first checked to be unchanged by the x mirror of both directions (what
// BrdfModel::mirror_symmetric promises).
TEST(EvaluationImage, BuildsASliceSymmetricAboutXFromOneHalf) {
  const char* entries[] = {
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.5, "ks": 0.5, "n": 50, "spacing": 0.5, "height": 0}})",
      R"({"name": "m", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.25, "variant": "duer"}})",
      R"({"name": "m", "model": "ashikhmin_shirley", "params": {"rd": 0.3, "rs": 0.1, "nu": 10, "nv": 400}})",
      R"({"name": "m", "model": "schlick_single", "params": {"c": 0.8, "r": 0.2, "p": 0.3}})",
      R"({"name": "m", "model": "lafortune", "params": {"rho_d": 0.2, "lobes": [{"cx": -0.9, "cy": -0.4, "cz": 0.6, "n": 20, "rho_s": 1}]}})",
      R"({"name": "m", "model": "blinn", "params": {"kd": 0.3, "ks": 0.7, "n": 100}})"};
  detail::Pcg32 rng(90);
  for (const char* entry : entries) {
    const Slice s = make_slice(entry, 40, 0);
    ASSERT_TRUE(s.brdf().mirror_symmetric()) << entry;
    for (int k = 0; k < 200; ++k) {
      const Dir wi = random_upper_direction(rng, 0.01), wo = random_upper_direction(rng, 0.01);
      const Dir mi{-wi.x, wi.y, wi.z}, mo{-wo.x, wo.y, wo.z};
      const double f = s.brdf().eval_luminance(wi, wo);
      ASSERT_NEAR(s.brdf().eval_luminance(mi, mo), f, 1e-12 * f) << entry;
    }
    const Dir wo{0, std::sin(0.7), std::cos(0.7)}, nudged{1e-300, wo.y, wo.z};
    ASSERT_TRUE(compiler::slice_mirrored_x(s.brdf(), wo) && !compiler::slice_mirrored_x(s.brdf(), nudged));
    auto image_of = [&](const Dir& w) {
      return nodes_of(compiler::EvaluationImage(s.brdf(), w, s.map(), compiler::EvaluationImage::resolution_for(kDepth), "m",
                                                compiler::EvaluationImage::coarsest_resolution_for(kDepth)));
    };
    const Nodes half = image_of(wo), whole = image_of(nudged);
    ASSERT_EQ(half.resolution, whole.resolution) << entry;
    // Schlick's crest h.x = 0 lies on the mirror line x = 0 itself: its search (the edges of
    // every cell it crosses) has no mirror half to skip, and is 2/3 of that image.
    EXPECT_LT(half.evaluations, (compiler::has_crest(s.brdf()) ? 0.8 : 0.65) * whole.evaluations) << entry;
    for (std::size_t n = 0; n < half.bound.size(); ++n) {
      ASSERT_NEAR(half.bound[n], whole.bound[n], 1e-9 * whole.bound[n] + 1e-300) << entry << " node " << n;
      ASSERT_NEAR(half.integral[n], whole.integral[n], 1e-9 * whole.integral[n] + 1e-300) << entry << " node " << n;
    }
  }
}


// The cells the rim cuts see at their outer corners the values continued from the rim, where
// cos θ (and so g) is 0 for a bounded f: a grazing peak inside them is bounded by their subgrid
// alone (the mirror direction has its own raise; a retro-reflection lobe at wi = wo does not).
// Random points over the rim band of grazing slices: g never exceeds the bound of the finest
// node holding the point.
TEST(EvaluationImage, BoundsAGrazingPeakInsideTheCellsTheRimCuts) {
  const char* entries[] = {
      R"({"name": "m", "model": "lafortune", "params": {"rho_d": 0.0, "lobes": [{"cx": 1, "cy": 1, "cz": 1, "n": 3000, "rho_s": 1}]}})",
      R"({"name": "m", "model": "lafortune", "params": {"rho_d": 0.0, "lobes": [{"cx": 1, "cy": 1, "cz": 1, "n": 300, "rho_s": 1}]}})",
      R"({"name": "m", "model": "ward", "params": {"rho_d": 0.0, "rho_s": 0.5, "alpha_x": 0.02}})",
      R"({"name": "m", "model": "minnaert", "params": {"rho": 0.8, "k": 0.3}})"};
  detail::Pcg32 rng(88);
  const int cells = 1 << kDepth;
  for (const char* entry : entries)
    for (const double theta : {86.0, 88.0, 89.0, 89.6}) {
      const Slice s = make_slice(entry, theta, 0);
      const compiler::EvaluationImage image = adaptive_image(s);
      const double band = 2.0 * std::sqrt(2.0) * 2.0 / image.resolution();  // two cells' diagonals
      const BrdfModel::Incident incident = s.brdf().incident(s.wo);
      for (int k = 0; k < 20000; ++k) {
        const double r = 1 - band * rng.next_double(), a = 2 * kPi * rng.next_double();
        const double px = r * std::cos(a), py = r * std::sin(a);
        const int ix = std::clamp(static_cast<int>((px + 1) / 2 * cells), 0, cells - 1);
        const int iy = std::clamp(static_cast<int>((py + 1) / 2 * cells), 0, cells - 1);
        const double g = compiler::disk_function(s.brdf(), incident, s.map(), px, py, "m");
        ASSERT_LE(g, image.node_bound(kDepth, ix, iy)) << entry << " at " << theta << "°, point (" << px << ", " << py << ")";
      }
    }
}

// Near the mirror direction MERL's φd is about the angle around it, so its 1° bins are wedges
// far narrower than a cell: a table with one bin slab ten times brighter than the rest, a
// wedge 1°–2° off the incidence plane at θh 0.71°–0.81°, falls between two vertex rows (the
// vertices never read it). The cells it crosses are bounded by their corners' bins.
TEST(EvaluationImage, BoundsAMeasuredBinNarrowerThanACell) {
  std::vector<float> rgb(3 * models::kMerlChannelSize, 0.1f);
  for (int id = 0; id < models::kMerlThetaD; ++id)
    for (int c = 0; c < 3; ++c) rgb[c * models::kMerlChannelSize + models::merl_offset(8, id, 1)] = 1.0f;
  BrdfModel brdf;
  ASSERT_TRUE(BrdfModel::from_coefficients(ModelId::merl, nullptr, 0, rgb.data(), &brdf));
  const Dir wo = incident_dir(56, 0);
  const DiskMap map = DiskMap::equal_area;
  const compiler::EvaluationImage image(brdf, wo, map, compiler::EvaluationImage::resolution_for(kDepth), "m");
  double mx, my;
  direction_to_disk(map, reflect_about_normal(wo), &mx, &my);
  const BrdfModel::Incident incident = brdf.incident(wo);
  const int cells = 1 << kDepth;
  detail::Pcg32 rng(23);
  int in_bright_bin = 0;
  for (int k = 0; k < 20000; ++k) {
    const double px = mx + 0.06 * (rng.next_double() - 0.5), py = my + 0.004 * (rng.next_double() - 0.5);
    const int ix = std::clamp(static_cast<int>((px + 1) / 2 * cells), 0, cells - 1);
    const int iy = std::clamp(static_cast<int>((py + 1) / 2 * cells), 0, cells - 1);
    const double g = compiler::disk_function(brdf, incident, map, px, py, "m");
    in_bright_bin += g > 0.5;
    ASSERT_LE(g, image.node_bound(kDepth, ix, iy)) << "point (" << px << ", " << py << ")";
  }
  EXPECT_GT(in_bright_bin, 20);  // the points do reach the bright wedge
}

}  // namespace
}  // namespace brdfbake::test
