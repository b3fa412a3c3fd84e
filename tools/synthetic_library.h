// The large synthetic material library the open and bake-memory benchmarks share: five
// isotropic models in turn, parameters varying from entry to entry (period 97), each at the
// library's default 90 slices. Entry i is named synthetic_name(i). And a library of measured
// materials, on a synthetic table in the MERL layout.
#pragma once

#include <cmath>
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

// A measured material in the MERL layout at `path`: a diffuse base and a θh lobe, the channels
// differing, unmeasured entries at θd > 86°.
inline void write_synthetic_merl_file(const std::string& path) {
  const std::size_t n = models::kMerlChannelSize;
  std::vector<double> t(3 * n);
  for (int ih = 0; ih < 90; ++ih)
    for (int id = 0; id < 90; ++id)
      for (int ip = 0; ip < 180; ++ip) {
        const double th = std::pow(ih / 90.0, 2) * kPi / 2, td = id / 90.0 * kPi / 2;
        const std::size_t i = ip + id * 180 + std::size_t(ih) * 180 * 90;
        for (int c = 0; c < 3; ++c)
          t[c * n + i] = id > 86 ? -1.0 : ((0.2 + 0.1 * c) / kPi + 2.0 * std::exp(-th * th / 0.02) * (1 + 0.5 * td)) / models::kMerlScale[c];
      }
  compiler::write_merl_file(path, t);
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
