// The large synthetic material library the open and bake-memory benchmarks share: five
// isotropic models in turn, parameters varying from entry to entry (period 97), each at the
// library's default 90 slices. Entry i is named synthetic_name(i). And synthetic tables in the
// MERL layout, which the measured benchmarks and the measured-albedo tests share.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/models/merl.h"

namespace brdfbake::tools {

inline std::string synthetic_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "m%05d", i);
  return buf;
}

inline void write_synthetic_library(const std::string& path, int count) {
  std::ofstream out(path);
  out << "{ \"materials\": [\n";
  for (int i = 0; i < count; ++i) {
    const double t = i % 97;
    const std::string n = synthetic_name(i);
    char buf[256];
    switch (i % 5) {
      case 0: std::snprintf(buf, sizeof buf, R"({"name": "%s", "model": "lambert", "params": {"albedo": %.4f}})", n.c_str(), 0.3 + 0.005 * t); break;
      case 1: std::snprintf(buf, sizeof buf, R"({"name": "%s", "model": "lewis", "params": {"kd": 0.3, "ks": 0.5, "n": %.2f}})", n.c_str(), 20 + t); break;
      case 2: std::snprintf(buf, sizeof buf, R"({"name": "%s", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": %.4f}})", n.c_str(), 0.05 + 0.002 * t); break;
      case 3:
        std::snprintf(buf, sizeof buf, R"({"name": "%s", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": %.4f, "f0": 0.6}})", n.c_str(),
                      0.1 + 0.003 * t);
        break;
      default: std::snprintf(buf, sizeof buf, R"({"name": "%s", "model": "blinn", "params": {"kd": 0.5, "ks": 0.3, "n": %.2f}})", n.c_str(), 10 + 2 * t);
    }
    out << "  " << buf << (i + 1 < count ? ",\n" : "\n");
  }
  out << "] }\n";
}

// Synthetic tables in the MERL layout (3 planar channels, unscaled; unmeasured entries −1), of
// a kind: "smooth" (a diffuse base and a θh lobe, the channels differing, unmeasured at
// θd > 86°; no noise), and, with ±3 % noise a bin (a (θh, θd) bin, constant in φd, when
// `phi_d_noise` is false) and the channels alike: "glossy" (a θh peak 0.6° wide), "sheen"
// (grazing θd, a ridge in φd), "retro" (θd near 0 at large θh), "holes" (rows of unmeasured θd
// and scattered unmeasured entries). An unknown kind is an empty table.
inline std::vector<double> synthetic_merl_table(const std::string& kind, bool phi_d_noise = true) {
  const std::size_t n = models::kMerlChannelSize;
  auto theta_h = [](int ih) { return double(ih) * ih / (90.0 * 90.0) * kPi / 2; };
  auto theta_d = [](int id) { return id * kPi / 180; };
  auto phi_d = [](int ip) { return ip * kPi / 180; };
  auto value = [&](int ih, int id, int ip) -> double {  // luminance, scaled as the reader scales
    const double th = theta_h(ih), td = theta_d(id);
    if (kind == "glossy") return 0.05 + 200 * std::exp(-th * th / 0.0001) * (1 + 0.3 * td);
    if (kind == "sheen")
      return 0.1 + 3 * std::exp(-std::pow(td - 1.5, 2) / 0.003) * (0.2 + std::pow(std::sin(th), 2)) +
             0.3 * std::exp(-std::pow(phi_d(ip) - 1.2, 2) / 0.05);
    if (kind == "retro") return 0.1 + 2 * std::exp(-td * td / 0.001 - std::pow(th - 0.8, 2) / 0.01);
    if (kind == "holes")
      return id > 86 || (id > 60 && id % 5 == 0) || (ih * 7 + id * 3 + ip) % 23 == 0 ? -1.0 : 0.2 + 20 * std::exp(-th * th / 0.002);
    return 0.0;
  };
  if (kind == "smooth") {
    std::vector<double> t(3 * n);
    for (int ih = 0; ih < 90; ++ih)
      for (int id = 0; id < 90; ++id)
        for (int ip = 0; ip < 180; ++ip) {
          const double th = std::pow(ih / 90.0, 2) * kPi / 2, td = id / 90.0 * kPi / 2;
          const std::size_t i = models::merl_offset(ih, id, ip);
          for (int c = 0; c < 3; ++c)
            t[c * n + i] = id > 86 ? -1.0 : ((0.2 + 0.1 * c) / kPi + 2.0 * std::exp(-th * th / 0.02) * (1 + 0.5 * td)) / models::kMerlScale[c];
        }
    return t;
  }
  if (kind != "glossy" && kind != "sheen" && kind != "retro" && kind != "holes") return {};
  std::vector<double> t(3 * n);
  std::uint64_t state = 7;  // a 64-bit LCG: noise in [0.97, 1.03)
  auto noise = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return 0.97 + 0.06 * double(state >> 11) / double(1ull << 53);
  };
  for (int ih = 0; ih < 90; ++ih)
    for (int id = 0; id < 90; ++id) {
      const double shared = noise();
      for (int ip = 0; ip < 180; ++ip) {
        const double v = value(ih, id, ip), scaled = v < 0 ? v : v * (phi_d_noise ? noise() : shared);
        const std::size_t i = models::merl_offset(ih, id, ip);
        for (int c = 0; c < 3; ++c) t[c * n + i] = scaled < 0 ? -1.0 : scaled / models::kMerlScale[c];
      }
    }
  return t;
}
inline void write_synthetic_merl_file(const std::string& path, const std::string& kind = "smooth") {
  compiler::write_merl_file(path, synthetic_merl_table(kind));
}

// `count` measured materials, each naming the measured file `file` (relative to the library).
inline void write_measured_library(const std::string& path, const std::string& file, int count) {
  std::ofstream out(path);
  out << "{ \"materials\": [\n";
  for (int i = 0; i < count; ++i)
    out << "  {\"name\": \"" << synthetic_name(i) << "\", \"model\": \"merl\", \"file\": \"" << file << "\"}" << (i + 1 < count ? ",\n" : "\n");
  out << "] }\n";
}

}  // namespace brdfbake::tools
