#include "brdfbake/compiler/merl_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/models/merl.h"

namespace brdfbake::compiler {

namespace {
// Where entry i of the file's table lies: channel and bin indices, for error messages.
std::string bin_name(std::size_t i) {
  static const char* const kChannel[3] = {"red", "green", "blue"};
  const std::size_t c = i / models::kMerlChannelSize, k = i % models::kMerlChannelSize;
  const std::size_t plane = std::size_t(models::kMerlThetaD) * models::kMerlPhiD;
  return std::string(kChannel[c]) + ", theta_h bin " + std::to_string(k / plane) + ", theta_d bin " +
         std::to_string(k % plane / models::kMerlPhiD) + ", phi_d bin " + std::to_string(k % models::kMerlPhiD);
}
}  // namespace

std::vector<float> read_merl_file(const std::string& path, const std::string& label) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(label + ": cannot open measured file '" + path + "'");
  const auto size = static_cast<std::uint64_t>(in.tellg());
  if (size != kMerlFileBytes)
    throw InputError(label + ": measured file '" + path + "' has " + std::to_string(size) + " bytes, a MERL file has " +
                     std::to_string(kMerlFileBytes));
  in.seekg(0);
  std::int32_t dims[3];
  in.read(reinterpret_cast<char*>(dims), sizeof dims);
  if (dims[0] != models::kMerlThetaH || dims[1] != models::kMerlThetaD || dims[2] != models::kMerlPhiD)
    throw InputError(label + ": measured file '" + path + "' has dimensions " + std::to_string(dims[0]) + " x " +
                     std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + ", expected 90 x 90 x 180");
  const std::size_t n = 3 * models::kMerlChannelSize;
  std::vector<double> raw(n);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(n * sizeof(double)));
  if (!in) throw InputError(label + ": cannot read measured file '" + path + "'");
  std::vector<float> rgb(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double scaled = raw[i] * models::kMerlScale[i / models::kMerlChannelSize];
    const bool finite = std::isfinite(raw[i]), fits = scaled <= std::numeric_limits<float>::max();  // a cast beyond is undefined
    if (!finite || !fits)
      throw InputError(label + ": measured file '" + path + "' has " + (finite ? "a value too large" : "a non-finite value") + " (" +
                       std::to_string(raw[i]) + ") at entry " + std::to_string(i) + " (" + bin_name(i) + ")");
    rgb[i] = raw[i] < 0 ? 0.0f : static_cast<float>(scaled);
  }
  return rgb;
}

std::uint16_t float_to_half(float f) {
  if (!(f <= 65504.0f)) return 0x7c00u;
  if (!(f > 0)) return 0;
  // The largest half not above f, then the nearer of it and the next (ties to the even one).
  std::uint16_t low;
  if (f < 0x1p-14f) {
    low = static_cast<std::uint16_t>(f * 0x1p24f);  // subnormal steps of 2^-24, exact in float
  } else {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    low = static_cast<std::uint16_t>((((bits >> 23) - 112u) << 10) | ((bits >> 13) & 0x3ffu));
  }
  if (low == 0x7bffu) return low;
  const float below = models::half_to_float(low), above = models::half_to_float(static_cast<std::uint16_t>(low + 1));
  if (f - below < above - f) return low;
  if (f - below > above - f) return static_cast<std::uint16_t>(low + 1);
  return (low & 1u) ? static_cast<std::uint16_t>(low + 1) : low;
}

void round_table_to_half(std::vector<float>* rgb, const std::string& path, const std::string& label) {
  for (std::size_t i = 0; i < rgb->size(); ++i) {
    const std::uint16_t h = float_to_half((*rgb)[i]);
    if (h == 0x7c00u)
      throw InputError(label + ": measured file '" + path + "' has a value (" + std::to_string((*rgb)[i]) + ", scaled) above 65504 at entry " +
                       std::to_string(i) + " (" + bin_name(i) + "): measured_precision half cannot hold it");
    (*rgb)[i] = models::half_to_float(h);
  }
}

void write_merl_file(const std::string& path, const std::vector<double>& unscaled_rgb) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::int32_t dims[3] = {models::kMerlThetaH, models::kMerlThetaD, models::kMerlPhiD};
  out.write(reinterpret_cast<const char*>(dims), sizeof dims);
  out.write(reinterpret_cast<const char*>(unscaled_rgb.data()), static_cast<std::streamsize>(unscaled_rgb.size() * sizeof(double)));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace brdfbake::compiler
