#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "commands.h"

namespace brdfbake::cli {
namespace {

constexpr int kStatusCount = static_cast<int>(SampleStatus::out_of_range) + 1;

// Why samples with a failed status failed, for the error line.
std::string why_failed(SampleStatus status) {
  switch (status) {
    case SampleStatus::below_horizon: return "had wo below the horizon";
    case SampleStatus::no_energy: return "found no energy for this direction";
    case SampleStatus::too_many_trials:
      return "gave up after " + std::to_string(Material::kMaxTrials) + " rejection trials (inspect shows the trials a sample needs)";
    case SampleStatus::out_of_range: return "had f or the pdf beyond float range";
    case SampleStatus::ok: break;
  }
  return "succeeded";
}

}  // namespace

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
  std::uint64_t failed[kStatusCount] = {};
  std::printf("x,y,z,pdf,weight\n");
  for (std::uint64_t i = 0; i < args.count; ++i) {
    const BsdfSample s = m->sample(wo, UniformSource(rng));
    if (!s.ok()) {
      ++failed[static_cast<int>(s.status)];
      continue;
    }
    // %.9g round-trips a float.
    std::printf("%.9g,%.9g,%.9g,%.9g,%.9g\n", s.wi.x, s.wi.y, s.wi.z, s.pdf, luminance(s.weight));
  }
  std::uint64_t total_failed = 0;
  std::string reasons;
  for (int k = 1; k < kStatusCount; ++k) {
    if (failed[k] == 0) continue;
    total_failed += failed[k];
    reasons += (reasons.empty() ? "" : "; ") + std::to_string(failed[k]) + " " + why_failed(static_cast<SampleStatus>(k));
  }
  if (total_failed) {
    std::fprintf(stderr, "brdfbake: error: %llu of %llu samples of material '%s' failed: %s\n",
                 static_cast<unsigned long long>(total_failed), static_cast<unsigned long long>(args.count),
                 args.material.c_str(), reasons.c_str());
    return 1;
  }
  return 0;
}

}  // namespace brdfbake::cli
