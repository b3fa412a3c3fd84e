// The test renderer's integrator: a path tracer that samples the BRDF alone (no light
// sampling, no MIS), so that an image's noise is the sampler's. Each hit draws one direction
// from its object's SurfaceSampler and multiplies the path by the sample's weight f·cos/pdf; a
// path ends on the light, on the sky, on a failed sample or after `bounces` hits.
// Deterministic: sample k of pixel p draws from PCG32 seeded by (seed, p) on stream k, so the
// image does not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "brdfbake/random.h"
#include "brdfbake/runtime.h"
#include "image.h"
#include "peer_sampler.h"
#include "scene.h"

namespace brdfbake::render {

// One way of drawing wi for wo in a hit's shading frame.
class SurfaceSampler {
 public:
  virtual ~SurfaceSampler() = default;
  // False when the sample failed (the path then ends); else wi and f·cos/pdf.
  virtual bool sample(const Vec3& wo, detail::Pcg32& rng, Vec3* wi, Rgb* weight) const = 0;
};

// brdfbake's Material::sample (rejection or one evaluation, as the Library was opened), fed by
// the path's generator.
std::unique_ptr<SurfaceSampler> material_sampler(const Material& material);
// A peer of tools/peers.
std::unique_ptr<SurfaceSampler> peer_sampler(std::unique_ptr<peers::Peer> peer);

struct RenderSettings {
  int width = 256, height = 256;
  int samples = 16;      // per pixel, unless `seconds` > 0
  double seconds = 0;    // > 0: passes of one sample a pixel until this much time went by
  int threads = 0;       // 0: every core
  int bounces = 3;
  std::uint64_t seed = 1;
  // Called after every pass (seconds mode) or every tenth of the rows, with the fraction done.
  std::function<void(double)> progress;
};

struct RenderResult {
  Image image;
  std::vector<int> object_of_pixel;  // the object the pixel's centre sees, −1 for sky or light
  int samples = 0;                   // per pixel
  double seconds = 0;                // wall time of the sampling passes
};

// Renders `scene` with samplers[i] on object i (borrowed). Throws if the counts differ.
RenderResult render(const Scene& scene, const std::vector<const SurfaceSampler*>& samplers, const RenderSettings& settings);

}  // namespace brdfbake::render
