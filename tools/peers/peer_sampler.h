// The samplers a renderer engineer would use instead of brdfbake, behind one interface, in
// float as a renderer writes them: for benchmarks (tools/) and tests, never the runtime.
//   uniform    uniform over the hemisphere, pdf 1/(2π)
//   cosine     pbrt-v4's SampleCosineHemisphere (Shirley's concentric disk), pdf cos θ/π
//   cosine lobe (sphere), (hemisphere)   the paper's lobes cos^n about the mirror direction on
//              S² and on Ω, the exponent fitted per material and elevation (peer_sampler.cpp)
//   phong      the model's own: a cos^n lobe about the mirror direction (Lafortune & Willems 1994)
//   blinn      the model's own: half vectors with density ∝ cos^n θh, reflected
//   ward       the model's own: Walter's half-vector sampling of Ward's Gaussian (2005 notes)
//   beckmann visible normals   Cook–Torrance's own: Heitz & d'Eon 2014, as pbrt-v3 draws them
//   ashikhmin-shirley lobe     the model's own half-vector sampling (Ashikhmin & Shirley 2000)
//   tabulated cdf NxN          the paper's uniform CDF at a memory budget (tabulated_cdf)
//   piecewise-linear NxN       pbrt-v4's PiecewiseLinear2D over the disk at a memory budget
//   adaptive cdf               Lawrence et al. 2005's Douglas–Peucker-compressed cascaded CDFs
//   factored JxK               Lawrence et al. 2004's non-negative factorisation in the half vector
// The model's own samplers are mixed with cosine sampling of the diffuse term by the lobes'
// albedos at the normal, as renderers do: the luminance of kd against that of ks (Blinn's
// normalised lobe), of 2π ks / (n + 2) (Phong's cos^n), of ρs (Ward's), of ks F(1)
// (Cook–Torrance's), of rs against rd (1 − rs) (Ashikhmin–Shirley's). Every peer's
// pdf() is the density its sample() draws from; a lobe's direction below the horizon is a
// failed sample (its mass is lost: over the hemisphere the pdf integrates to less than 1).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "brdfbake/runtime.h"

namespace brdfbake::peers {

struct PeerSample {
  Vec3 wi;
  float pdf = 0;  // solid angle, equal to Peer::pdf(wo, wi)
  Rgb weight;     // f · cos θi / pdf
  bool ok = false;
};

class Peer {
 public:
  virtual ~Peer() = default;
  virtual std::string name() const = 0;
  // A direction for wo (unit, above the surface) from three uniforms in [0, 1): the first picks
  // the lobe where there are two, the others place the direction.
  virtual PeerSample sample(const Vec3& wo, float u0, float u1, float u2) const = 0;
  // The density sample() draws wi from; 0 below the horizon.
  virtual float pdf(const Vec3& wo, const Vec3& wi) const = 0;
  // The bytes of tables it holds (0 for the analytic samplers).
  virtual std::size_t bytes() const { return 0; }
};

// uniform, cosine and the two fitted cosine lobes for any material, and the model's own
// sampler where it has one (phong, blinn, ward, cook_torrance, ashikhmin_shirley); each
// evaluates f with `material` (borrowed: it must outlive them).
std::vector<std::unique_ptr<Peer>> peers_for(const Material& material);

// The paper's uniform CDF as a table at a given memory (`bytes`, e.g. the material's section in
// the baked file): a piecewise-constant 2D CDF over the disk per elevation slice. Isotropic
// materials.
std::unique_ptr<Peer> tabulated_cdf(const Material& material, std::size_t bytes);

// pbrt-v4's PiecewiseLinear2D (Dupuy & Jakob 2018): g on an (N+1)² grid of vertices over the
// equal-area disk per elevation slice, sampled by the marginal–conditional warp of its bilinear
// interpolant, N chosen so that its tables take `bytes`. Isotropic materials.
std::unique_ptr<Peer> piecewise_linear(const Material& material, std::size_t bytes);

// Lawrence, Rusinkiewicz & Ramamoorthi 2005: per elevation slice a marginal CDF over
// 1 − cos θi and a conditional over the azimuth, each compressed by Douglas–Peucker
// (adaptive_cdf_peer.cpp). Isotropic materials.
std::unique_ptr<Peer> adaptive_cdf(const Material& material);

// Lawrence, Rusinkiewicz & Ramamoorthi 2004: f·cos in the half vector factored by NMF into
// `j_terms` products of a function of θo and one of h, each of the latter into `k_terms`
// products of 1D functions of θh and φh, sampled by their 1D CDFs (factored_peer.cpp; the
// paper used J × K = 2 × 3, 2 × 1 and 2 × 2 for its jars). Isotropic materials.
std::unique_ptr<Peer> factored(const Material& material, int j_terms = 2, int k_terms = 2);

// pbrt-v4's SampleCosineHemisphere in float: Shirley's concentric map, then z = sqrt(1 − r²).
Vec3 cosine_hemisphere(float u0, float u1);

}  // namespace brdfbake::peers
