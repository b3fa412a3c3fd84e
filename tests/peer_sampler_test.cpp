// The peer samplers (tools/peers) pass the test brdfbake's samplers pass: their samples follow
// the pdf they report (chi-square, 500 000 samples a case, Šidák-corrected 1 % over the
// cases), a failed sample is one below the horizon, and each weight is f · cos / pdf.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "brdfbake/random.h"
#include "chi_square.h"
#include "peer_sampler.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

constexpr int kSamples = 500000;
constexpr double kAlpha = 0.01;
const double kThetas[] = {0.0, 35.0, 80.0};

// Each material with the peers it has: uniform, cosine and the fitted cosine lobes everywhere,
// its own lobe where there is one (isotropic and anisotropic Ward).
const char* kMaterials[] = {
    R"({"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}})",
    R"({"name": "phong", "model": "phong", "params": {"kd": 0.3, "ks": 0.6, "n": 40}})",
    R"({"name": "blinn", "model": "blinn", "params": {"kd": 0.4, "ks": 0.5, "n": 100}})",
    R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})",
    R"({"name": "brushed", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3, "variant": "duer"}})",
    R"({"name": "copper", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.25, "f0": 0.6}})",
    R"({"name": "glaze", "model": "cook_torrance", "params": {"kd": 0.3, "ks": 0.7, "m": 0.08, "n": 1.5}})",
    R"({"name": "as", "model": "ashikhmin_shirley", "params": {"rd": 0.4, "rs": 0.3, "nu": 30, "nv": 300}})",
};
constexpr int kMaterialCount = 8;
constexpr int kPeerCases = 4 * kMaterialCount + 7;  // uniform, cosine and two cosine lobes on every material, seven own lobes

// The peer's samples at θ 0°, 35° and 80° follow its pdf; `cases` is the suite's count of peers.
// `integral_tolerance`: how far the chi-square helper's integral of the pdf may be from the
// samples' share; its adaptive Simpson resolves a piecewise-constant pdf's jumps less well
// (the tabulated CDF's, as the one-evaluation sampler's: chi_square_test.cpp).
void expect_follows(const peers::Peer& peer, const Material& m, int cases, double integral_tolerance = 3e-3) {
  for (const double theta : kThetas) {
    const Vec3 wo = incident(theta, 30);
    detail::Pcg32 rng(17);
    std::vector<Vec3> dirs;
    dirs.reserve(kSamples);
    for (int k = 0; k < kSamples; ++k) {
      const peers::PeerSample s = peer.sample(wo, float(rng.next_double()), float(rng.next_double()), float(rng.next_double()));
      if (!s.ok) {
        ASSERT_LE(s.wi.z, 0.0f) << peer.name() << ": a failed sample above the horizon, θ " << theta << " wi " << s.wi.x << " " << s.wi.y << " pdf " << peer.pdf(wo, s.wi);
        continue;
      }
      ASSERT_EQ(s.pdf, peer.pdf(wo, s.wi)) << peer.name();
      const double expected = luminance(m.eval(wo, s.wi)) * s.wi.z / s.pdf;
      ASSERT_NEAR(luminance(s.weight), expected, 1e-5 * expected + 1e-12) << peer.name();
      dirs.push_back(s.wi);
    }
    const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(peer.pdf(wo, wi)); }, {}, kSamples);
    const std::string what = std::string(m.name()) + " " + peer.name() + " θ=" + std::to_string(theta);
    EXPECT_LE(r.pdf_integral, 1.0 + integral_tolerance) << what << ": " << r.detail;
    EXPECT_NEAR(r.pdf_integral, double(dirs.size()) / kSamples, integral_tolerance) << what << ": the pdf's mass is not the samples' share";
    EXPECT_GE(r.p_value, sidak(kAlpha, cases * 3)) << what << ": " << r.detail;
  }
}

TEST(PeerSampler, EveryPeerFollowsItsPdf) {
  TempDir dir;
  const auto lib = open_library(bake_json(dir, library_json(std::vector<std::string>(kMaterials, kMaterials + kMaterialCount), R"({"slices": 4})")));
  int cases = 0;
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    const auto peers = peers::peers_for(m);
    ASSERT_EQ(peers.size(), m.model() == ModelId::lambert ? 4u : 5u) << m.name();
    for (const auto& peer : peers) {
      ++cases;
      expect_follows(*peer, m, kPeerCases);
    }
  }
  EXPECT_EQ(cases, kPeerCases);
}

// The tabulated CDF at two memory budgets, a coarse grid and a fine one, on the isotropic
// materials (90 slices, as baked by default): its samples follow its pdf, which integrates to
// one (a 1500² midpoint sum over the disk, at wo turned off its table's azimuth).
TEST(PeerSampler, TheTabulatedCdfFollowsItsPdfAtTwoBudgets) {
  TempDir dir;
  const auto lib = open_library(bake_json(dir, library_json({kMaterials[1], kMaterials[3], kMaterials[5]})));
  for (std::size_t i = 0; i < lib->size(); ++i)
    for (const std::size_t bytes : {std::size_t(8) << 10, std::size_t(1) << 20}) {
      const auto peer = peers::tabulated_cdf(lib->material(i), bytes);
      expect_follows(*peer, lib->material(i), 6, 1e-2);
      for (const double theta : kThetas)
        EXPECT_NEAR(pdf_integral_over_disk([&](const Vec3& wi) { return double(peer->pdf(incident(theta, 30), wi)); }, 1500), 1.0, 2e-3)
            << peer->name() << " θ " << theta;
    }
}

// The table peers of Lawrence et al. (2004's factorisation, 2005's adaptive CDFs) and pbrt-v4's
// piecewise-linear 2D distribution, on isotropic materials at 90 slices: their samples follow
// their pdf (a point off the disk, or a half vector reflecting below the horizon, is a failed
// sample, so the pdf's mass is the share of samples that succeed), and the piecewise-linear
// table fits the memory it was given.
TEST(PeerSampler, TheLawrencePeersAndThePiecewiseLinearTableFollowTheirPdf) {
  TempDir dir;
  const auto lib = open_library(bake_json(dir, library_json({kMaterials[1], kMaterials[3], kMaterials[5]})));
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    const std::size_t budget = std::size_t(64) << 10;
    const auto linear = peers::piecewise_linear(m, budget);
    EXPECT_LE(linear->bytes(), budget) << linear->name();
    EXPECT_GE(linear->bytes(), budget / 2) << linear->name();
    expect_follows(*linear, m, 9, 1e-2);
    const auto adaptive = peers::adaptive_cdf(m);
    EXPECT_GT(adaptive->bytes(), 0u);
    expect_follows(*adaptive, m, 9, 1e-2);
    for (const double theta : kThetas)
      EXPECT_NEAR(pdf_integral_over_disk([&](const Vec3& wi) { return double(adaptive->pdf(incident(theta, 30), wi)); }, 1500), 1.0, 2e-3)
          << adaptive->name() << " θ " << theta << ": its CDFs cover the hemisphere";
    expect_follows(*peers::factored(m, 2, 2), m, 9, 1e-2);
  }
}

}  // namespace
}  // namespace brdfbake::test
