// The large synthetic material library the open and bake-memory benchmarks share: five
// isotropic models in turn, parameters varying from entry to entry (period 97), each at the
// library's default 90 slices. Entry i is named synthetic_name(i).
#pragma once

#include <cstdio>
#include <fstream>
#include <string>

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

}  // namespace brdfbake::tools
