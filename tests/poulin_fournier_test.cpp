// Poulin–Fournier's f against its definition integrated by brute force: points spread densely
// over one period of the cross-section (the cylinder's exposed arc and the floor between two
// cylinders), each counted when rays towards wi and wo leave it without hitting a cylinder (a
// 2D ray–circle test, independent of the model's lit intervals), weighted by the Phong lobe
// about its own normal. The model's closed-form Lambert part, its lit and seen arcs, floor
// shadows and its Gauss–Legendre lobe quadrature all have to agree with that.
#include <gtest/gtest.h>

#include <cmath>

#include "brdfbake/models/poulin_fournier.h"
#include "brdfbake/random.h"
#include "model/bake_model.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

struct Cylinders {
  double kd, ks, n, spacing, height, tangent;
};

// Whether the ray from (u, z) along (du, dz) meets the circle of radius 1 about (cu, cz) ahead.
bool hits_circle(double u, double z, double du, double dz, double cu, double cz) {
  const double ou = u - cu, oz = z - cz;
  const double a = du * du + dz * dz, b = ou * du + oz * dz, c = ou * ou + oz * oz - 1;
  const double disc = b * b - a * c;
  if (disc <= 0) return false;
  const double far = (-b + std::sqrt(disc)) / a;
  return far > 1e-12 && (c > 1e-12 || -b > 0);  // outside and ahead, or leaving from inside
}

double brute_force(const Cylinders& p, const Dir& wi, const Dir& wo, int points) {
  const double tx = std::cos(p.tangent), ty = std::sin(p.tangent), period = 2 + p.spacing;
  const Dir across{-ty, tx, 0};  // the cross-section's u axis in 3D
  auto cross = [&](const Dir& w, double* du, double* dz) { *du = dot(w, across), *dz = w.z; };
  double iu, iz, ou, oz;
  cross(wi, &iu, &iz);
  cross(wo, &ou, &oz);
  // A point leaves towards a direction when no cylinder of the neighbourhood blocks the ray.
  auto clear = [&](double u, double z, double du, double dz, int own) {
    for (int k = -2; k <= 3; ++k)
      if (k != own && hits_circle(u, z, du, dz, k * period, p.height)) return false;
    return true;
  };
  auto local = [&](const Dir& normal) {
    const double ni = dot(normal, wi), no = dot(normal, wo);
    if (ni <= 0 || no <= 0) return 0.0;
    const Dir r{2 * no * normal.x - wo.x, 2 * no * normal.y - wo.y, 2 * no * normal.z - wo.z};
    const double lobe = std::max(0.0, dot(r, wi));
    return (p.kd / kPi + p.ks * (p.n + 2) / (2 * kPi) * std::pow(lobe, p.n)) * ni * no;
  };
  double sum = 0;
  const double psi_max = std::acos(std::clamp(-p.height, -1.0, 1.0));
  const double arc_step = 2 * psi_max / points;
  for (int j = 0; j < points; ++j) {  // the exposed arc of cylinder 0, midpoints in ψ
    const double psi = -psi_max + (j + 0.5) * arc_step;
    const double u = std::sin(psi), z = p.height + std::cos(psi);
    if (!clear(u, z, iu, iz, 0) || !clear(u, z, ou, oz, 0)) continue;
    const Dir normal{across.x * std::sin(psi), across.y * std::sin(psi), std::cos(psi)};
    sum += local(normal) * arc_step;
  }
  const double foot = std::sqrt(std::max(0.0, 1 - p.height * p.height));
  const double floor_step = (period - 2 * foot) / points;
  for (int j = 0; j < points; ++j) {  // the floor between cylinders 0 and 1
    const double u = foot + (j + 0.5) * floor_step;
    if (!clear(u, 0, iu, iz, 99) || !clear(u, 0, ou, oz, 99)) continue;
    sum += local(Dir{0, 0, 1}) * floor_step;
  }
  return sum / (period * wi.z * wo.z);
}

TEST(PoulinFournier, MatchesABruteForceIntegralOfItsDefinition) {
  // Midpoint sums cut off at the visibility edges are off by ~one step's share (1/20000) of a
  // term: the tolerance allows that, not an arc, a shadow or a lobe wrongly computed.
  const Cylinders sets[] = {
      {0.5, 0.5, 50, 0.5, 0, 0},          // half-cylinders touching (MODELS.md's defaults)
      {0.2, 0.8, 10, 2.0, -0.5, 0.52},    // low, widely spaced, tangent 30°
      {0.4, 0.6, 200, 0.3, 0.6, 1.2},     // tall, close, sharp lobe
      {0.0, 1.0, 1, 1.0, -1.0, 0.0},      // flat floor alone
      {0.0, 1.0, 50, 0.5, 0.0, 0.3},      // the lobe alone
  };
  detail::Pcg32 rng(20261215);
  for (const Cylinders& p : sets) {
    models::PoulinFournier model;
    const double c[6] = {p.kd, p.ks, p.n, p.spacing, p.height, p.tangent};
    ASSERT_TRUE(model.load(c));
    double worst = 0;
    for (int k = 0; k < 60; ++k) {
      const Dir wi = random_upper_direction(rng, 0.02), wo = random_upper_direction(rng, 0.02);
      const double expected = brute_force(p, wi, wo, 20000), got = model.eval(wi, wo);
      const double error = std::fabs(got - expected) / std::max(expected, 1e-3);
      worst = std::max(worst, error);
      EXPECT_LT(error, 2e-3) << "height " << p.height << " n " << p.n << ": f " << got << " vs " << expected << " wi (" << wi.x
                             << ", " << wi.y << ", " << wi.z << ") wo (" << wo.x << ", " << wo.y << ", " << wo.z << ")";
    }
    RecordProperty("worst_relative_error_height_" + std::to_string(p.height), std::to_string(worst));
  }
}

// Near the mirror configuration of a small incidence the whole lobe lies inside the lit and
// seen arc, where it is integrated by Gauss–Hermite (n κ ≥ 20): against the definition summed
// at 200 000 points (edge error ~5e-6 of a term), within 1e-4 — a rule off by more than that
// (a width off by 3 % fails it).
TEST(PoulinFournier, AWholeLobeInsideTheArcMatchesTheDefinitionClosely) {
  Cylinders lobe{0.0, 1.0, 50, 0.5, 0.0, 0.0};
  detail::Pcg32 rng(31);
  for (const double n : {20.0, 50.0, 1000.0}) {
    lobe.n = n;
    models::PoulinFournier model;
    const double c[6] = {lobe.kd, lobe.ks, lobe.n, lobe.spacing, lobe.height, lobe.tangent};
    ASSERT_TRUE(model.load(c));
    for (int k = 0; k < 8; ++k) {
      const double theta = 0.2 + 0.4 * rng.next_double(), phi = 2 * kPi * rng.next_double(), spread = 0.02 * rng.next_double();
      const Dir wo{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      const Dir wi = normalize(Dir{-wo.x + spread, -wo.y, wo.z});
      const double expected = brute_force(lobe, wi, wo, 200000), got = model.eval(wi, wo);
      EXPECT_NEAR(got, expected, 1e-4 * expected) << "n " << n << " wo (" << wo.x << ", " << wo.y << ", " << wo.z << ")";
    }
  }
}

// Where the lit and seen arc excludes the lobe's peak the whole arc is one falling tail: pairs
// found where a 4-point tail rule was 58 % and 8 % low, then pairs near the mirror
// configuration (where most of the lobe's pieces are tails), the lobe alone (kd = 0).
TEST(PoulinFournier, ArcsThatExcludeTheLobesPeakMatchTheDefinition) {
  const Cylinders lobe{0.0, 1.0, 50, 0.5, 0.0, 0.3};
  models::PoulinFournier model;
  const double c[6] = {lobe.kd, lobe.ks, lobe.n, lobe.spacing, lobe.height, lobe.tangent};
  ASSERT_TRUE(model.load(c));
  const Dir found[2][2] = {  // {wi, wo}
      {{-0.92395047306663269, 0.3671139918530732, 0.10743761122459546},
       {0.55545483448603239, 0.76690487026854437, 0.32144493588246403}},
      {{0.57226614781475682, 0.79764377297486577, 0.1904622469143942},
       {-0.92099832749218713, 0.36065122396311089, 0.14728467473061757}}};
  for (const auto& pair : found) {
    const Dir wi = normalize(pair[0]), wo = normalize(pair[1]);
    const double expected = brute_force(lobe, wi, wo, 200000);
    EXPECT_NEAR(model.eval(wi, wo), expected, 2e-3 * expected);
  }
  detail::Pcg32 rng(77);
  for (const double n : {20.0, 50.0, 500.0}) {
    Cylinders p = lobe;
    p.n = n;
    const double cn[6] = {p.kd, p.ks, p.n, p.spacing, p.height, p.tangent};
    ASSERT_TRUE(model.load(cn));
    for (int k = 0; k < 40; ++k) {
      const Dir wo = random_upper_direction(rng, 0.02), spread = random_upper_direction(rng, 0.02);
      const double t = 0.4 * rng.next_double();  // wi between wo's mirror and a random direction
      const Dir wi = normalize(Dir{-wo.x + t * (spread.x + wo.x), -wo.y + t * (spread.y + wo.y),
                                   std::max(0.02, wo.z + t * (spread.z - wo.z))});
      const double expected = brute_force(p, wi, wo, 20000), got = model.eval(wi, wo);
      EXPECT_LT(std::fabs(got - expected), 2e-3 * std::max(expected, 1e-3))
          << "n " << n << ": f " << got << " vs " << expected << " wi (" << wi.x << ", " << wi.y << ", " << wi.z
          << ") wo (" << wo.x << ", " << wo.y << ", " << wo.z << ")";
    }
  }
}

// Where a shadow's or the floor's edge cuts the arc within 4 widths on one side of the lobe's
// peak and the other side is whole, that side is half a Gauss–Hermite sum and the cut side one
// Gauss–Legendre piece. Random pairs are kept when the model's Section puts them there (the width as lobe_integral forms it: w² = peak / (4 n A)); against the
// definition summed at 10⁶ points, within 1e-4 — a half taken twice or a piece left out is off
// by tens of per cent.
TEST(PoulinFournier, ALobeCutOnOneSideNearItsPeakMatchesTheDefinition) {
  Cylinders lobe{0.0, 1.0, 50, 0.5, 0.0, 0.0};
  detail::Pcg32 rng(2026);
  for (const double n : {50.0, 1000.0}) {
    lobe.n = n;
    models::PoulinFournier model;
    const double c[6] = {lobe.kd, lobe.ks, lobe.n, lobe.spacing, lobe.height, lobe.tangent};
    ASSERT_TRUE(model.load(c));
    int found = 0;
    for (int tries = 0; tries < 200000 && found < 4; ++tries) {
      const Dir wo = random_upper_direction(rng, 0.05), wi = random_upper_direction(rng, 0.05);
      const models::PoulinFournier::Incident o = model.incident(wo);
      const double ri = std::hypot(wi.y, wi.z);
      const models::PoulinFournier::Section sc = model.section(std::atan2(wi.y, wi.z), wi.z, wi.y, ri, o);
      const double big_a = ri * o.r, peak = big_a * (1 + sc.cos_io) - dot(wi, wo);
      if (!(sc.b > sc.a) || !(peak > 0.5)) continue;  // a highlight, not a lobe e^-60 down
      const double width = std::sqrt(peak / (4 * n * big_a)), centre = 0.5 * (sc.psi + o.psi);
      const double left = (centre - sc.a) / width, right = (sc.b - centre) / width;
      if (!((left >= 7 && right >= 0.5 && right < 3.5) || (right >= 7 && left >= 0.5 && left < 3.5))) continue;
      ++found;
      const double expected = brute_force(lobe, wi, wo, 1000000), got = model.eval(wi, wo);
      EXPECT_NEAR(got, expected, 1e-4 * expected) << "n " << n << " sides " << left << ", " << right << " widths";
    }
    EXPECT_EQ(found, 4) << "n " << n;
  }
}

// Where the arc cuts a side of the lobe beyond its inner piece (4 to 5 widths from the peak),
// that side is half a Gauss–Hermite sum less a Laguerre tail beyond the cut. The tail is
// 6e-5 … 6e-7 of the side, so against the definition summed at points it hides in their
// error: the check is f rebuilt from the model's own Section with the lobe's integral by
// Simpson's rule on 2·10⁵ intervals, within 1e-8 (measured: 3.4e-9 at n 50, 1.2e-9 at 1 000).
// Without the tail subtracted the same pairs are up to 2.9e-6 and 2.3e-5 off. The other side
// is anywhere from its inner piece to whole.
TEST(PoulinFournier, ALobeCutBeyondItsInnerPieceMatchesADenseRuleOfItsIntegral) {
  detail::Pcg32 rng(4242);
  for (const double n : {50.0, 1000.0}) {
    models::PoulinFournier model;
    const double c[6] = {0.0, 1.0, n, 0.5, 0.0, 0.0};
    ASSERT_TRUE(model.load(c));
    int found = 0;
    double worst = 0;
    for (int tries = 0; tries < 2000000 && found < 12; ++tries) {
      const Dir wo = random_upper_direction(rng, 0.05), wi = random_upper_direction(rng, 0.05);
      const models::PoulinFournier::Incident o = model.incident(wo);
      const double ri = std::hypot(wi.y, wi.z), cosio = dot(wi, wo);
      const models::PoulinFournier::Section sc = model.section(std::atan2(wi.y, wi.z), wi.z, wi.y, ri, o);
      const double big_a = ri * o.r, big_b = big_a * sc.cos_io - cosio, peak = big_a + big_b;
      if (!(sc.b > sc.a) || !(peak > 0.5) || !(n * big_a >= 40 * peak)) continue;  // Gaussian enough
      const double width = std::sqrt(peak / (4 * n * big_a)), centre = 0.5 * (sc.psi + o.psi);
      const double left = (centre - sc.a) / width, right = (sc.b - centre) / width;
      const bool cut_beyond = (left >= 4 && left < 5 && right >= 0) || (right >= 4 && right < 5 && left >= 0);
      if (!cut_beyond) continue;
      ++found;
      auto integrand = [&](double psi) {
        const double r = big_a * std::cos(2 * (psi - centre)) + big_b;
        return r > 0 ? std::pow(r, n) * 0.5 * (r + cosio) : 0.0;
      };
      constexpr int kIntervals = 200000;
      const double step = (sc.b - sc.a) / kIntervals;
      double lobe = integrand(sc.a) + integrand(sc.b);
      for (int k = 1; k < kIntervals; ++k) lobe += (k % 2 ? 4 : 2) * integrand(sc.a + k * step);
      lobe *= step / 3;
      const double lobe_norm = (n + 2) / (2 * kPi), mirror = dot(o.mirror, wi);
      const double floor_part = sc.floor_seen > 0 && mirror > 0 ? sc.floor_seen * lobe_norm * std::pow(mirror, n) * wi.z * wo.z : 0.0;
      const double expected = (lobe_norm * lobe + floor_part) / (model.period * wi.z * wo.z), got = model.eval(wi, wo);
      worst = std::max(worst, std::fabs(got - expected) / expected);
      EXPECT_NEAR(got, expected, 1e-8 * expected) << "n " << n << " sides " << left << ", " << right << " widths";
    }
    EXPECT_EQ(found, 12) << "n " << n;
    RecordProperty("worst_relative_error_n_" + std::to_string(static_cast<int>(n)), std::to_string(worst));
  }
}

// eval's lit-and-seen arc skips the neighbour's shadow (an arcsine) where its edge cannot fall
// inside wo's arc. Against arc_lit cut by wo's arc, which always takes it: the same interval to
// the bit wherever it is not empty, over shapes with the floor contact above, at and below the
// horizon's ψ (height 0.6, 0, −0.5) and a turned axis. A wrong side or sign in the test moves
// an end by up to π/2.
TEST(PoulinFournier, TheLitAndSeenArcTakesTheShadowWhereverItCuts) {
  const double shapes[4][6] = {{0.5, 0.5, 50, 0.5, 0, 0}, {0.2, 0.8, 200, 0.3, 0.6, 0.7}, {0.1, 0.9, 10, 3, -0.5, 0}, {0, 1, 5, 0.05, 0.9, 1.2}};
  detail::Pcg32 rng(808);
  for (const auto& c : shapes) {
    models::PoulinFournier model;
    ASSERT_TRUE(model.load(c));
    int cut = 0;
    for (int k = 0; k < 50000; ++k) {
      const Dir wo = random_upper_direction(rng, 0.01), wi = random_upper_direction(rng, 0.01);
      const models::PoulinFournier::Incident o = model.incident(wo);
      const double iu = -wi.x * model.ty + wi.y * model.tx, ri = std::hypot(iu, wi.z), psi = std::atan2(iu, wi.z);
      const models::PoulinFournier::Interval lit = model.arc_lit(psi, wi.z / ri);
      const double a = std::max(lit.lo, o.arc.lo), b = std::min(lit.hi, o.arc.hi);
      const models::PoulinFournier::Interval seen = model.lit_and_seen(psi, wi.z, iu, ri, o);
      if (!(b > a) && !(seen.hi > seen.lo)) continue;
      ASSERT_EQ(seen.lo, a) << "height " << c[4] << " psi " << psi;
      ASSERT_EQ(seen.hi, b) << "height " << c[4] << " psi " << psi;
      // Where the shadow ends the arc, not ψ ± π/2, the floor contact or wo's arc.
      cut += (b != std::min(std::min(psi + kPi / 2, model.psi_max), o.arc.hi)) || (a != std::max(std::max(psi - kPi / 2, -model.psi_max), o.arc.lo));
    }
    EXPECT_GT(cut, 1000) << "height " << c[4];  // the shadow did cut, often
  }
}

// Half-cylinders spaced 0.5 apart (period P 2.5) seen from the normal: along ψ > 0 the lit
// arc runs from the terminator to the floor contact, past where the neighbour's shadow starts
// (cos ψ = 2/P, beyond the contact: no change), until that shadow reaches the contact at
// cos ψ = 1/(P − 1), where it also covers the whole floor. The regime changes there and nowhere
// else in (0, π/2), and f there (Lambert only, along λ = 0) kinks: its one-sided slopes differ.
TEST(PoulinFournier, ItsSectionRegimeChangesWhereTheNeighboursShadowReachesTheFloor) {
  models::PoulinFournier model;
  const double c[6] = {1.0, 0.0, 1, 0.5, 0.0, 0.0};
  ASSERT_TRUE(model.load(c));
  const Dir wo{0, 0, 1};
  const models::PoulinFournier::Incident in = model.incident(wo);
  const double kink = std::acos(1 / 1.5);
  auto regime = [&](double psi) { return model.section_regime(psi, in); };
  auto f = [&](double psi) { return model.eval(Dir{0, std::sin(psi), std::cos(psi)}, wo, in) * std::cos(psi); };
  EXPECT_NE(regime(kink - 1e-9), regime(kink + 1e-9));
  const double h = 1e-5, left = (f(kink) - f(kink - h)) / h, right = (f(kink + h) - f(kink)) / h;
  EXPECT_GT(std::fabs(left - right), 0.1 * std::fabs(left)) << "slopes " << left << ", " << right;
  for (const auto& [a, b] : {std::pair{1e-6, kink - 1e-6}, {kink + 1e-6, kPi / 2 - 1e-6}}) {
    const unsigned code = regime(a);
    for (int i = 1; i <= 400; ++i) EXPECT_EQ(regime(a + (b - a) * i / 400), code) << "ψ " << a + (b - a) * i / 400;
  }
}


// The incident restricted to one cross-section angle ψ (the axial albedo evaluates along such
// lines) gives f as the plain incident does, to rounding: wi at random (ψ, λ) for grey, RGB
// (three channels) and luminance-only RGB materials, including arcs the neighbours shadow.
TEST(PoulinFournier, ASectionedIncidentGivesTheSameValues) {
  const char* entries[] = {
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.5, "ks": 0.5, "n": 50, "spacing": 0.5, "height": 0}})",
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": 0.2, "ks": 0.8, "n": [20, 50, 200], "spacing": 2, "height": -0.5, "tangent_deg": 30}})",
      R"({"name": "m", "model": "poulin_fournier", "params": {"kd": [0.1, 0.2, 0.3], "ks": 0.6, "n": 1000, "spacing": 0.1, "height": 0.6}})"};
  detail::Pcg32 rng(404);
  for (const char* entry : entries) {
    const auto material = parse_material(entry);
    const BrdfModel& brdf = material->brdf;
    double axis[2];
    ASSERT_TRUE(compiler::cross_section_axis(brdf, axis));
    for (int k = 0; k < 200; ++k) {
      const Dir wo = random_upper_direction(rng, 0.02);
      const BrdfModel::Incident incident = brdf.incident(wo);
      const double psi = kPi * (rng.next_double() - 0.5);
      const BrdfModel::Incident at_psi = compiler::cross_section_incident(brdf, incident, psi);
      for (int j = 0; j < 20; ++j) {
        const double lambda = 0.999 * kPi * (rng.next_double() - 0.5), cl = std::cos(lambda), sl = std::sin(lambda);
        const double across = cl * std::sin(psi);
        const Dir wi{sl * axis[0] - across * axis[1], sl * axis[1] + across * axis[0], cl * std::cos(psi)};
        const double f = brdf.eval_luminance(wi, incident);
        ASSERT_NEAR(brdf.eval_luminance(wi, at_psi), f, 1e-11 * f + 1e-300) << entry << " ψ " << psi << " λ " << lambda;
      }
    }
  }
}

}  // namespace
}  // namespace brdfbake::test
