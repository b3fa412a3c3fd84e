// The test renderer (tools/render): its geometry, its images, its error figure, and its
// integrator — in a furnace (a uniform sky, no light) every sampler's image converges to the
// directional albedo, so two samplers' images agree pixel for pixel up to noise, and a Lambert
// sphere under rejection or cosine sampling is its albedo exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <png.h>

#include "path_tracer.h"
#include "test_support.h"

namespace brdfbake::test {
namespace {

using render::Image;
using render::V3;

TEST(RenderScene, ARayMeetsASphereAndAJarCapWhereGeometrySaysItDoes) {
  render::Scene s = render::make_scene("spheres", 1);
  const auto hit = s.intersect({{0, -10, 0}, {0, 1, 0}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->distance, 9.0, 1e-12);
  EXPECT_NEAR(hit->frame.n.y, -1.0, 1e-12);
  EXPECT_NEAR(dot(hit->frame.t, hit->frame.n), 0.0, 1e-12);
  EXPECT_NEAR(dot(cross(hit->frame.t, hit->frame.b), hit->frame.n), 1.0, 1e-12);  // right-handed
  EXPECT_FALSE(s.intersect({{0, -10, 0}, {0, -1, 0}}).has_value());
  render::Scene jars = render::make_scene("jars", 1);  // base at z = −1, height 2, radius 0.8
  const auto cap = jars.intersect({{0.3, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(cap.has_value());
  EXPECT_NEAR(cap->distance, 4.0, 1e-12);
  EXPECT_NEAR(cap->frame.n.z, 1.0, 1e-12);
  const auto side = jars.intersect({{0, -10, 0.5}, {0, 1, 0}});
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(side->distance, 10 - 0.8, 1e-12);
  EXPECT_THROW(render::make_scene("teapots", 1), std::runtime_error);
}

TEST(RenderImage, AnExrReadsBackBitForBitAndAPngCarriesTheToneMappedValues) {
  TempDir dir;
  Image image(3, 2);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = float(i) * 0.37f + 1e-7f;
  image.rgb[0] = 0, image.rgb[1] = 1;
  render::write_exr(dir.path("a.exr"), image);
  const Image back = render::read_exr(dir.path("a.exr"));
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  EXPECT_EQ(back.rgb, image.rgb);
  render::write_png(dir.path("a.png"), image);
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, dir.path("a.png").c_str()));
  png.format = PNG_FORMAT_RGB;
  std::vector<png_byte> bytes(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr));
  EXPECT_EQ(bytes[0], 0);    // 0 → 0
  EXPECT_EQ(bytes[1], 255);  // 1 → 255
  EXPECT_EQ(bytes[3 * 5], 255);  // clamped
  EXPECT_THROW(render::read_exr(dir.path("missing.exr")), std::runtime_error);
}

TEST(RenderImage, TheMeanRelativeErrorIsTheMeanOfEachPixelsShare) {
  Image ref(2, 1), img(2, 1);
  for (int c = 0; c < 3; ++c) ref.rgb[c] = 1, ref.rgb[3 + c] = 3, img.rgb[c] = 1.1f, img.rgb[3 + c] = 3;
  const double epsilon = 0.01 * 2;  // 1 % of the mean reference luminance
  EXPECT_NEAR(render::mean_relative_error(img, ref), (0.1 / (1 + epsilon) + 0) / 2, 1e-6);
  EXPECT_NEAR(render::mean_relative_error(img, ref, {0, 1}, 0), 0.1 / (1 + 0.01), 1e-6);
  EXPECT_THROW(render::mean_relative_error(img, ref, {0, 0}, 1), std::runtime_error);
  EXPECT_THROW(render::mean_relative_error(Image(1, 1), ref), std::runtime_error);
}

// One sphere in a furnace: a uniform white sky, the light removed.
render::Scene furnace() {
  render::Scene s = render::make_scene("spheres", 1);
  s.uniform_sky = Rgb{1, 1, 1};
  s.light.edge_u = s.light.edge_v = {0, 0, 0};
  return s;
}

render::RenderResult render_with(const render::SurfaceSampler& sampler, int threads, std::uint64_t seed) {
  render::RenderSettings settings;
  settings.width = settings.height = 48;
  settings.samples = 32;
  settings.threads = threads;
  settings.seed = seed;
  return render::render(furnace(), {&sampler}, settings);
}

// Pixels whose whole footprint lies on the sphere (they and their eight neighbours see it).
std::vector<std::size_t> inner_pixels(const render::RenderResult& r) {
  std::vector<std::size_t> inner;
  const int w = r.image.width, h = r.image.height;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) all = all && r.object_of_pixel[std::size_t(y + dy) * w + x + dx] == 0;
      if (all) inner.push_back(std::size_t(y) * w + x);
    }
  return inner;
}

TEST(RenderFurnace, ALambertSphereIsItsAlbedoUnderRejectionAndCosineSampling) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, R"({"materials": [{"name": "chalk", "model": "lambert", "params": {"albedo": 0.8}}]})"));
  const Material& m = lib->material(0);
  auto rejection = render::material_sampler(m);
  std::unique_ptr<render::SurfaceSampler> cosine;
  for (auto& p : peers::peers_for(m))
    if (p->name() == "cosine") cosine = render::peer_sampler(std::move(p));
  ASSERT_TRUE(cosine);
  for (const render::SurfaceSampler* s : {rejection.get(), cosine.get()}) {
    const render::RenderResult r = render_with(*s, 2, 1);
    const auto inner = inner_pixels(r);
    ASSERT_GT(inner.size(), 500u);
    for (std::size_t p : inner)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(r.image.rgb[3 * p + c], 0.8f, 2e-5f) << "pixel " << p;
  }
}

// Two samplers' furnace images of one material differ by noise alone: over the inner pixels,
// the mean difference is within 5 standard errors of zero (a z-test at about 6e-7, seeds fixed).
// With `at_most`, b may converge below a (a sampler that never draws part of the hemisphere).
void expect_same_image(const render::SurfaceSampler& a, const render::SurfaceSampler& b, const std::string& what, bool at_most = false) {
  const render::RenderResult ra = render_with(a, 2, 3), rb = render_with(b, 2, 4);
  const auto inner = inner_pixels(ra);
  double sum = 0, sum2 = 0, level = 0;
  for (std::size_t p : inner) {
    const double d = luminance(ra.image.rgb[3 * p], ra.image.rgb[3 * p + 1], ra.image.rgb[3 * p + 2]) -
                     luminance(rb.image.rgb[3 * p], rb.image.rgb[3 * p + 1], rb.image.rgb[3 * p + 2]);
    sum += d, sum2 += d * d;
    level += luminance(ra.image.rgb[3 * p], ra.image.rgb[3 * p + 1], ra.image.rgb[3 * p + 2]);
  }
  const double n = double(inner.size()), mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
  EXPECT_GT(level / n, 0.02) << what << ": the furnace image is black";
  EXPECT_LE(at_most ? -mean : std::fabs(mean), 5 * se + 1e-6) << what << ": mean difference " << mean << ", standard error " << se;
}

TEST(RenderFurnace, EverySamplerConvergesToTheSameImage) {
  TempDir dir;
  const std::string baked = bake_json(dir, R"({"materials": [
      {"name": "blinn", "model": "blinn", "params": {"kd": 0.4, "ks": 0.5, "n": 100}},
      {"name": "brushed", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.3, "variant": "duer"}},
      {"name": "copper", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.25, "f0": 0.6}}]})");
  auto lib = open_library(baked);
  auto one = open_library(baked, SliceChoice::nearest, SliceSampler::one_evaluation);
  for (std::size_t i = 0; i < lib->size(); ++i) {
    const Material& m = lib->material(i);
    auto rejection = render::material_sampler(m);
    expect_same_image(*rejection, *render::material_sampler(one->material(i)), std::string(m.name()) + " one-eval");
    for (auto& p : peers::peers_for(m)) {
      const std::string what = std::string(m.name()) + " " + p->name();
      // The paper's lobes draw only within 90° of the mirror direction (and on S² lose what
      // falls below the horizon): where f reaches farther they converge below the albedo.
      const bool lobe = p->name().rfind("cosine lobe", 0) == 0;
      expect_same_image(*rejection, *render::peer_sampler(std::move(p)), what, lobe);
    }
  }
}

TEST(RenderFurnace, TheImageIsTheSameForAnyThreadCount) {
  TempDir dir;
  auto lib = open_library(bake_json(dir, R"({"materials": [{"name": "blinn", "model": "blinn", "params": {"kd": 0.4, "ks": 0.5, "n": 100}}]})"));
  auto s = render::material_sampler(lib->material(0));
  EXPECT_EQ(render_with(*s, 1, 9).image.rgb, render_with(*s, 2, 9).image.rgb);
  EXPECT_NE(render_with(*s, 2, 9).image.rgb, render_with(*s, 2, 10).image.rgb);
}

}  // namespace
}  // namespace brdfbake::test
