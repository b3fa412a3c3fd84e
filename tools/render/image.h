// Float RGB images of the test renderer: EXR in and out (Debian's OpenEXR, 32-bit float
// channels), tone-mapped PNG out (libpng), and the error of an image against its reference.
#pragma once

#include <string>
#include <vector>

namespace brdfbake::render {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row-major, 3 floats a pixel, linear radiance
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(std::size_t(3) * w * h, 0.0f) {}
  float* pixel(int x, int y) { return &rgb[3 * (std::size_t(y) * width + x)]; }
  const float* pixel(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

// Throw std::runtime_error naming the file on failure.
void write_exr(const std::string& path, const Image& image);
Image read_exr(const std::string& path);
// Linear radiance × 2^exposure, clamped, sRGB-encoded, 8 bits.
void write_png(const std::string& path, const Image& image, double exposure = 0);

// The mean relative error of `image` against `reference` over the pixels where mask == id
// (all pixels where mask is empty): the mean of |L − L_ref| / (L_ref + ε), L the luminance,
// ε = 1 % of the mean reference luminance over those pixels, so that dark pixels do not
// dominate. Throws if the sizes differ or no pixel is selected.
double mean_relative_error(const Image& image, const Image& reference, const std::vector<int>& mask = {}, int id = 0);

}  // namespace brdfbake::render
