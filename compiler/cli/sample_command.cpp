#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "commands.h"

namespace brdfbake::cli {

int run_sample(const SampleArgs& args) {
  if (!(args.theta_deg >= 0 && args.theta_deg < 90))
    throw std::runtime_error("--theta " + std::to_string(args.theta_deg) + " is not in [0, 90): the incident direction must be above the surface");
  if (!std::isfinite(args.phi_deg)) throw std::runtime_error("--phi must be finite");
  Library lib;
  std::string error;
  OpenOptions options;
  options.slice_choice = args.blend ? SliceChoice::blend : SliceChoice::nearest;
  options.materials = {args.material};  // the others are not inflated; a missing one fails the open
  if (!lib.open(args.file, &error, options)) throw std::runtime_error(error);
  const Material* m = &lib.material(0);  // the only one opened

  const double t = args.theta_deg * kPi / 180, p = args.phi_deg * kPi / 180;
  const Vec3 wo{static_cast<float>(std::sin(t) * std::cos(p)), static_cast<float>(std::sin(t) * std::sin(p)),
                static_cast<float>(std::cos(t))};
  detail::Pcg32 rng(args.seed);
  std::uint64_t failed = 0;
  std::printf("x,y,z,pdf,weight\n");
  for (std::uint64_t i = 0; i < args.count; ++i) {
    const BsdfSample s = m->sample(wo, UniformSource(rng));
    if (!s.ok()) {
      ++failed;
      continue;
    }
    // %.9g round-trips a float.
    std::printf("%.9g,%.9g,%.9g,%.9g,%.9g\n", s.wi.x, s.wi.y, s.wi.z, s.pdf, luminance(s.weight));
  }
  if (failed) {
    std::fprintf(stderr, "brdfbake: error: %llu of %llu samples failed (material '%s' has no energy for this direction)\n",
                 static_cast<unsigned long long>(failed), static_cast<unsigned long long>(args.count), args.material.c_str());
    return 1;
  }
  return 0;
}

}  // namespace brdfbake::cli
