#include "path_tracer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace brdfbake::render {

namespace {

class MaterialSampler : public SurfaceSampler {
 public:
  explicit MaterialSampler(const Material& m) : m_(m) {}
  bool sample(const Vec3& wo, detail::Pcg32& rng, Vec3* wi, Rgb* weight) const override {
    const BsdfSample s = m_.sample(wo, UniformSource(rng));
    *wi = s.wi, *weight = s.weight;
    return s.ok();
  }

 private:
  const Material& m_;
};

class PeerSurfaceSampler : public SurfaceSampler {
 public:
  explicit PeerSurfaceSampler(std::unique_ptr<peers::Peer> p) : p_(std::move(p)) {}
  bool sample(const Vec3& wo, detail::Pcg32& rng, Vec3* wi, Rgb* weight) const override {
    const float u0 = float(rng.next_double()), u1 = float(rng.next_double()), u2 = float(rng.next_double());
    const peers::PeerSample s = p_->sample(wo, u0, u1, u2);
    *wi = s.wi, *weight = s.weight;
    return s.ok;
  }

 private:
  std::unique_ptr<peers::Peer> p_;
};

Vec3 unit(Vec3 v) {
  const float l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / l, v.y / l, v.z / l};
}

// One path's radiance (see the header).
Rgb trace(const Scene& scene, const std::vector<const SurfaceSampler*>& samplers, Ray ray, int bounces, detail::Pcg32& rng) {
  double beta[3] = {1, 1, 1};
  for (int depth = 0;; ++depth) {
    const std::optional<Hit> hit = scene.intersect(ray);
    Rgb emitted;
    if (!hit) emitted = scene.sky(ray.dir);
    else if (hit->object < 0) emitted = scene.light.radiance;
    if (!hit || hit->object < 0) return {float(beta[0] * emitted.r), float(beta[1] * emitted.g), float(beta[2] * emitted.b)};
    if (depth == bounces) return {};
    const Vec3 wo = unit(hit->frame.to_local(-1.0 * ray.dir));
    Vec3 wi;
    Rgb w;
    if (wo.z <= 0 || !samplers[std::size_t(hit->object)]->sample(wo, rng, &wi, &w)) return {};
    beta[0] *= w.r, beta[1] *= w.g, beta[2] *= w.b;
    if (beta[0] == 0 && beta[1] == 0 && beta[2] == 0) return {};
    const V3 dir = normalized(hit->frame.to_world(wi));
    ray = {hit->point + 1e-7 * hit->frame.n, dir};
  }
}

// Adds one sample (index `pass`) to every pixel of rows [0, height), rows shared by `threads`.
void render_pass(const Scene& scene, const std::vector<const SurfaceSampler*>& samplers, const RenderSettings& s, int pass, int threads,
                 std::vector<double>* sum) {
  std::atomic<int> next_row{0};
  auto work = [&] {
    for (int y; (y = next_row.fetch_add(1)) < s.height;)
      for (int x = 0; x < s.width; ++x) {
        const std::uint64_t p = std::uint64_t(y) * std::uint64_t(s.width) + std::uint64_t(x);
        detail::Pcg32 rng(detail::mix64(s.seed * 0x9e3779b97f4a7c15ull + p), std::uint64_t(pass));
        const double jx = rng.next_double(), jy = rng.next_double();
        const Rgb l = trace(scene, samplers, scene.camera_ray(x + jx, y + jy, s.width, s.height), s.bounces, rng);
        double* out = &(*sum)[3 * p];
        out[0] += l.r, out[1] += l.g, out[2] += l.b;
      }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace

std::unique_ptr<SurfaceSampler> material_sampler(const Material& material) { return std::make_unique<MaterialSampler>(material); }
std::unique_ptr<SurfaceSampler> peer_sampler(std::unique_ptr<peers::Peer> peer) { return std::make_unique<PeerSurfaceSampler>(std::move(peer)); }

RenderResult render(const Scene& scene, const std::vector<const SurfaceSampler*>& samplers, const RenderSettings& s) {
  if (samplers.size() != scene.objects.size())
    throw std::runtime_error(std::to_string(samplers.size()) + " samplers for " + std::to_string(scene.objects.size()) + " objects");
  if (s.width < 1 || s.height < 1 || (s.samples < 1 && s.seconds <= 0)) throw std::runtime_error("empty render");
  const int threads = s.threads > 0 ? s.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  RenderResult r;
  r.image = Image(s.width, s.height);
  r.object_of_pixel.assign(std::size_t(s.width) * s.height, -1);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      if (const auto hit = scene.intersect(scene.camera_ray(x + 0.5, y + 0.5, s.width, s.height)))
        r.object_of_pixel[std::size_t(y) * s.width + x] = hit->object;
  std::vector<double> sum(r.image.rgb.size(), 0.0);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (int pass = 0; s.seconds > 0 ? (pass == 0 || elapsed() < s.seconds) : pass < s.samples; ++pass) {
    render_pass(scene, samplers, s, pass, threads, &sum);
    r.samples = pass + 1;
    if (s.progress) s.progress(s.seconds > 0 ? std::min(1.0, elapsed() / s.seconds) : double(r.samples) / s.samples);
  }
  r.seconds = elapsed();
  for (std::size_t i = 0; i < sum.size(); ++i) r.image.rgb[i] = float(sum[i] / r.samples);
  return r;
}

}  // namespace brdfbake::render
