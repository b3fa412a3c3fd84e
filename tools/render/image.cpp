#include "image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <png.h>

#include "brdfbake/vec.h"

namespace brdfbake::render {

namespace {

Imf::FrameBuffer frame_buffer(float* rgb, int width) {
  Imf::FrameBuffer fb;
  const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(width);
  fb.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb), xs, ys));
  fb.insert("G", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb + 1), xs, ys));
  fb.insert("B", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb + 2), xs, ys));
  return fb;
}

std::uint8_t srgb8(float linear) {
  const double c = std::clamp(double(linear), 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return std::uint8_t(std::lround(s * 255));
}

}  // namespace

void write_exr(const std::string& path, const Image& image) {
  try {
    Imf::Header header(image.width, image.height);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame_buffer(const_cast<float*>(image.rgb.data()), image.width));
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write EXR: " + e.what());
  }
}

Image read_exr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    Image image(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
    for (const char* c : {"R", "G", "B"})
      if (!file.header().channels().findChannel(c)) throw std::runtime_error(std::string("no channel ") + c);
    // The frame buffer's origin is the data window's corner.
    float* origin = image.rgb.data() - 3 * (std::ptrdiff_t(window.min.y) * image.width + window.min.x);
    file.setFrameBuffer(frame_buffer(origin, image.width));
    file.readPixels(window.min.y, window.max.y);
    return image;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read EXR: " + e.what());
  }
}

void write_png(const std::string& path, const Image& image, double exposure) {
  std::vector<std::uint8_t> bytes(image.rgb.size());
  const float scale = float(std::exp2(exposure));
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = srgb8(image.rgb[i] * scale);
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width);
  png.height = png_uint_32(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, bytes.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot write PNG: " + png.message);
}

double mean_relative_error(const Image& image, const Image& reference, const std::vector<int>& mask, int id) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::runtime_error("the image is " + std::to_string(image.width) + "x" + std::to_string(image.height) + ", its reference " +
                             std::to_string(reference.width) + "x" + std::to_string(reference.height));
  const std::size_t n = std::size_t(image.width) * image.height;
  auto lum = [](const std::vector<float>& v, std::size_t i) { return luminance(v[3 * i], v[3 * i + 1], v[3 * i + 2]); };
  double mean_ref = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (mask.empty() || mask[i] == id) mean_ref += lum(reference.rgb, i), ++count;
  if (count == 0) throw std::runtime_error("no pixel of object " + std::to_string(id) + " in the image");
  const double epsilon = std::max(0.01 * mean_ref / double(count), 1e-30);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (mask.empty() || mask[i] == id) sum += std::fabs(lum(image.rgb, i) - lum(reference.rgb, i)) / (lum(reference.rgb, i) + epsilon);
  return sum / double(count);
}

}  // namespace brdfbake::render
