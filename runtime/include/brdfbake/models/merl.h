// MERL measured BRDFs (Matusik et al. 2003), indexed exactly as the reference reader
// (MERL's BRDFRead.cpp) does: half/difference angles, nearest bin,
//   θh bin = int(sqrt(θh / (π/2)) · 90), θd bin = int(θd / (π/2) · 90),
//   φd folded to [0, π) (reciprocity), bin = int(φd / π · 180), each clamped to its range
//   (and φd within 1e-12 of π taken as 0: see merl_bin).
// The table is 3 planar channels of 90 · 90 · 180 values, already scaled by the reader's
// 1/1500, 1.15/1500, 1.66/1500, with unmeasured (negative) entries set to 0; as floats, or as
// IEEE 754 half-precision numbers where the material was baked with measured_precision half.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include "brdfbake/vec.h"

namespace brdfbake::models {

inline constexpr int kMerlThetaH = 90, kMerlThetaD = 90, kMerlPhiD = 180;
inline constexpr std::size_t kMerlChannelSize = std::size_t(kMerlThetaH) * kMerlThetaD * kMerlPhiD;
inline constexpr double kMerlScale[3] = {1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0};
inline constexpr double kMerlFoldSnap = 1e-12;  // rad: see merl_bin

// The bin of the direction pair (wi, wo), both above the surface: θh, θd and φd indices.
struct MerlBin {
  int theta_h, theta_d, phi_d;
};
inline MerlBin merl_bin(const Dir& wi, const Dir& wo) {
  const Dir h = normalize(wi + wo);
  const double theta_h = std::acos(std::clamp(h.z, -1.0, 1.0));
  // Difference vector: wi expressed in the frame where h is the pole — rotate by −φh about
  // the normal, then by −θh about the binormal (the reader's rotate_vector calls), with the
  // rotations' cosines and sines read off h itself rather than from its angles (the same up to
  // rounding; docs/performance.md).
  const double rho = std::sqrt(h.x * h.x + h.y * h.y);
  const double cp = rho > 0 ? h.x / rho : 1.0, sp = rho > 0 ? h.y / rho : 0.0;
  const double tx = wi.x * cp + wi.y * sp, ty = -wi.x * sp + wi.y * cp, tz = wi.z;
  const double ct = h.z, st = rho;
  const double dx = tx * ct - tz * st, dy = ty, dz = tx * st + tz * ct;
  const double theta_d = std::acos(std::clamp(dz, -1.0, 1.0));
  double phi_d = std::atan2(dy, dx);
  if (phi_d < 0) phi_d += kPi;
  // At wo = n every pair lies on the fold φd = 0 ≡ π, where rounding alone picked bin 0 or 179
  // (the reader's way): within kMerlFoldSnap of π counts as 0, so a slice at normal incidence
  // reads one bin, the one its albedo integrates.
  if (phi_d > kPi - kMerlFoldSnap) phi_d = 0;

  int ih = 0;
  if (theta_h > 0) ih = std::clamp(int(std::sqrt(theta_h / (kPi / 2)) * kMerlThetaH), 0, kMerlThetaH - 1);
  const int id = std::clamp(int(theta_d / (kPi / 2) * kMerlThetaD), 0, kMerlThetaD - 1);
  const int ip = std::clamp(int(phi_d / kPi * kMerlPhiD), 0, kMerlPhiD - 1);
  return {ih, id, ip};
}
// Offset of a bin in one channel of the table.
inline std::size_t merl_offset(int theta_h, int theta_d, int phi_d) {
  return std::size_t(phi_d) + std::size_t(theta_d) * kMerlPhiD + std::size_t(theta_h) * kMerlPhiD * kMerlThetaD;
}
inline std::size_t merl_index(const Dir& wi, const Dir& wo) {
  const MerlBin b = merl_bin(wi, wo);
  return merl_offset(b.theta_h, b.theta_d, b.phi_d);
}

// The float value of an IEEE 754 binary16 number that is finite (exponent field below 31),
// exactly: zero and subnormals are the mantissa times 2^-24, normals move their exponent and
// mantissa into a float's fields.
inline float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16, exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
  if (exponent == 0) return (sign ? -1.0f : 1.0f) * float(mantissa) * 0x1p-24f;
  const std::uint32_t bits = sign | ((exponent + 112u) << 23) | (mantissa << 13);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

struct Merl {
  const float* rgb = nullptr;            // 3 * kMerlChannelSize values, borrowed; or
  const std::uint16_t* rgb_half = nullptr;  // the same in half precision (finite, non-negative)

  Rgb eval_rgb(const Dir& wi, const Dir& wo) const {
    if (wi.z <= 0 || wo.z <= 0 || (rgb == nullptr && rgb_half == nullptr)) return {};
    return rgb_at(merl_index(wi, wo));
  }
  double eval(const Dir& wi, const Dir& wo) const { return luminance(eval_rgb(wi, wo)); }
  // The bin at `offset` (merl_offset) and its luminance: what eval_rgb and eval return for its pairs.
  Rgb rgb_at(std::size_t offset) const {
    if (rgb_half != nullptr)
      return {half_to_float(rgb_half[offset]), half_to_float(rgb_half[offset + kMerlChannelSize]),
              half_to_float(rgb_half[offset + 2 * kMerlChannelSize])};
    return {rgb[offset], rgb[offset + kMerlChannelSize], rgb[offset + 2 * kMerlChannelSize]};
  }
  double luminance_at(std::size_t offset) const { return luminance(rgb_at(offset)); }
};

}  // namespace brdfbake::models
