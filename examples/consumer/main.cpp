// Opens the baked file(s) named on the command line and samples every material: the weight of
// a sample is f·cos/pdf, and pdf() must give back the sample's own density.
#include <cstdio>
#include <random>
#include <string>

#include "brdfbake/runtime.h"

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    brdfbake::Library lib;
    std::string error;
    if (!lib.open(argv[a], &error)) {
      std::fprintf(stderr, "consumer: %s\n", error.c_str());
      return 1;
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const brdfbake::Vec3 wo{0.5f, 0.0f, 0.8660254f};
    for (std::size_t i = 0; i < lib.size(); ++i) {
      const brdfbake::Material& m = lib.material(i);
      double mean = 0;
      const int n = 4096;
      for (int k = 0; k < n; ++k) {
        const brdfbake::BsdfSample s = m.sample(wo, u(rng), u(rng));
        if (!s.ok() || s.pdf != m.pdf(wo, s.wi)) {
          std::fprintf(stderr, "consumer: %s: a sample failed or its pdf differs from pdf()\n", std::string(m.name()).c_str());
          return 1;
        }
        mean += brdfbake::luminance(s.weight) / n;
      }
      std::printf("%s %s: mean weight %.4f (the albedo at 30 degrees)\n", argv[a], std::string(m.name()).c_str(), mean);
    }
  }
  return 0;
}
