// brdfbake_disk_plot: one slice of a baked material over its disk (the paper's Figures 1, 2
// and 4): the quadtree's leaves — each rejection rectangle filled by its bound on a log scale,
// a symmetric slice's mirrored half drawn too — and the directions sample() draws for the
// slice's own incident direction, as points on the disk.
// Usage: brdfbake_disk_plot LIBRARY.brdfbake --material M --theta DEG [--leaves F.png]
//          [--samples F.png] [--count N] [--size PIXELS]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/leaf_rect.h"
#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "image.h"

using namespace brdfbake;

namespace {

// A perceptual ramp from dark blue (t = 0) to yellow (t = 1), linear values.
void ramp(double t, float* rgb) {
  static const float kStops[4][3] = {{0.02f, 0.01f, 0.12f}, {0.05f, 0.20f, 0.45f}, {0.10f, 0.55f, 0.30f}, {0.95f, 0.85f, 0.05f}};
  t = std::clamp(t, 0.0, 1.0) * 3;
  const int i = std::min(int(t), 2);
  const double f = t - i;
  for (int c = 0; c < 3; ++c) rgb[c] = float(kStops[i][c] * (1 - f) + kStops[i + 1][c] * f);
}

struct Canvas {
  render::Image image;
  int size;
  explicit Canvas(int n) : image(n, n), size(n) {
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double px = to_disk(x), py = -to_disk(y);
        const float v = px * px + py * py < 1 ? 0.6f : 1.0f;
        std::fill(image.pixel(x, y), image.pixel(x, y) + 3, v);
      }
  }
  double to_disk(int i) const { return (i + 0.5) / size * 2 - 1; }
  int to_pixel(double p) const { return std::clamp(int((p + 1) / 2 * size), 0, size - 1); }
  // Fills [x0, x1] × [y0, y1] (disk coordinates) with `rgb`, its border dark.
  void rect(double x0, double y0, double x1, double y1, const float* rgb) {
    const int a = to_pixel(x0), b = to_pixel(x1), top = to_pixel(-y1), bottom = to_pixel(-y0);
    for (int y = top; y <= bottom; ++y)
      for (int x = a; x <= b; ++x) {
        const bool border = x == a || x == b || y == top || y == bottom;
        for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = border ? 0.0f : rgb[c];
      }
  }
  void dot(double px, double py, const float* rgb) {
    const int cx = to_pixel(px), cy = to_pixel(-py);
    for (int y = std::max(0, cy - 1); y <= std::min(size - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(size - 1, cx + 1); ++x) std::copy(rgb, rgb + 3, image.pixel(x, y));
  }
};

void draw_leaves(const fb::Slice& slice, Canvas* canvas) {
  double lo = 1e300, hi = 0;
  for (const fb::Leaf* l : *slice.leaves())
    if (l->bound() > 0) lo = std::min(lo, double(l->bound())), hi = std::max(hi, double(l->bound()));
  const double span = hi > lo ? std::log(hi / lo) : 1;
  const double mx = slice.half() == fb::SliceHalf::left ? -1 : 1, my = slice.half() == fb::SliceHalf::lower ? -1 : 1;
  for (const fb::Leaf* l : *slice.leaves()) {
    float rgb[3];
    ramp(l->bound() > 0 ? std::log(l->bound() / lo) / span : 0, rgb);
    const double x0 = fb::leaf_x0(*l), y0 = fb::leaf_y0(*l), x1 = x0 + fb::leaf_width(*l), y1 = y0 + fb::leaf_height(*l);
    canvas->rect(x0, y0, x1, y1, rgb);
    if (slice.half() == fb::SliceHalf::left) canvas->rect(mx * x1, y0, mx * x0, y1, rgb);
    if (slice.half() == fb::SliceHalf::lower) canvas->rect(x0, my * y1, x1, my * y0, rgb);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string baked, name, leaves_png, samples_png;
  double theta_deg = 0;
  int count = 4000, size = 512;
  CLI::App app{"One slice of a baked material over its disk: leaves and samples"};
  app.add_option("library", baked, "Baked library (.brdfbake)")->required()->check(CLI::ExistingFile);
  app.add_option("--material", name, "Material")->required();
  app.add_option("--theta", theta_deg, "Incident elevation (degrees): the nearest slice is drawn")->check(CLI::Range(0.0, 90.0));
  app.add_option("--leaves", leaves_png, "PNG of the leaves");
  app.add_option("--samples", samples_png, "PNG of the samples");
  app.add_option("--count", count, "Samples drawn")->check(CLI::Range(1, 10000000));
  app.add_option("--size", size, "Image side, pixels")->check(CLI::Range(16, 8192));
  CLI11_PARSE(app, argc, argv);
  try {
    Library lib;
    std::string error;
    OpenOptions options;
    options.materials = {name};
    if (!lib.open(baked, &error, options)) throw std::runtime_error(error);
    const Material& m = *lib.find(name);
    std::size_t best = 0;
    for (std::size_t k = 0; k < m.slice_count(); ++k)
      if (std::fabs(m.slice_info(k).theta - theta_deg * kPi / 180) + std::fabs(m.slice_info(k).phi) <
          std::fabs(m.slice_info(best).theta - theta_deg * kPi / 180) + std::fabs(m.slice_info(best).phi))
        best = k;
    const auto* data = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
    const fb::Slice& slice = *data->slices()->Get(flatbuffers::uoffset_t(best));
    const DiskMap map = DiskMap(data->settings()->disk_map());
    const SliceInfo info = m.slice_info(best);
    std::printf("%s: slice %zu at theta %.2f deg, %u leaves stored, mean trials %.3f\n", name.c_str(), best, info.theta * 180 / kPi,
                info.leaf_count, info.envelope / info.integral);
    if (!leaves_png.empty()) {
      Canvas canvas(size);
      draw_leaves(slice, &canvas);
      render::write_png(leaves_png, canvas.image);
    }
    if (!samples_png.empty()) {
      Canvas canvas(size);
      const Vec3 wo{float(std::sin(info.theta)), 0, float(std::cos(info.theta))};
      detail::Pcg32 rng(7);
      const float red[3] = {0.8f, 0.02f, 0.01f};
      for (int i = 0; i < count; ++i) {
        const BsdfSample s = m.sample(wo, UniformSource(rng));
        if (!s.ok()) continue;
        double px, py;
        direction_to_disk(map, {s.wi.x, s.wi.y, s.wi.z}, &px, &py);
        canvas.dot(px, py, red);
      }
      render::write_png(samples_png, canvas.image);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "brdfbake_disk_plot: %s\n", e.what());
    return 1;
  }
  return 0;
}
