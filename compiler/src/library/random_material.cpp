#include "brdfbake/compiler/random_material.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace brdfbake::compiler {
namespace {

double draw(const NumericParameter& p, detail::Pcg32& rng, const RandomDraw& how) {
  const double u = rng.next_double();
  if (p.name == how.band) return how.band_lo * std::pow(how.band_hi / how.band_lo, u);
  if (how.range_ends) {
    const double end = rng.next_double();
    if (end < 1.0 / 6) return p.lo;
    if (end < 2.0 / 6) return p.hi;
  }
  const double top = how.range_ends ? p.hi : std::min(p.hi, how.exponent_cap);
  if (p.hi >= 1000 && p.lo >= 0) return p.lo + std::expm1(u * std::log1p(top - p.lo));  // exponents: log-uniform
  return p.lo + u * (p.hi - p.lo);
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string value_json(const NumericParameter& p, detail::Pcg32& rng, bool rgb, const RandomDraw& how) {
  if (!rgb || p.name == how.band) return number_text(draw(p, rng, how));
  const double r = draw(p, rng, how), g = draw(p, rng, how), b = draw(p, rng, how);
  return "[" + number_text(r) + ", " + number_text(g) + ", " + number_text(b) + "]";
}

// Weights in [−1.5, 1.5], redrawn until the lobe's peak rho_s · max|c|^n is one the library
// accepts (≤ 1e12).
std::string random_lobe(const ModelTable& t, detail::Pcg32& rng, const RandomDraw& how) {
  double c[3], n = 0, rho = 0;
  do {
    for (double& w : c) w = -1.5 + 3 * rng.next_double();
    n = draw(t.lobe[3], rng, how), rho = draw(t.lobe[4], rng, how);
  } while (!(rho * std::pow(std::max({std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2])}), n) <= 1e12));
  return "{\"cx\": " + number_text(c[0]) + ", \"cy\": " + number_text(c[1]) + ", \"cz\": " + number_text(c[2]) +
         ", \"n\": " + number_text(n) + ", \"rho_s\": " + number_text(rho) + "}";
}

}  // namespace

std::string random_material_entry(const ModelTable& t, const std::string& name, detail::Pcg32& rng, const RandomDraw& how) {
  std::string params;
  auto add = [&](const std::string& key, const std::string& value) { params += (params.empty() ? "" : ", ") + ("\"" + key + "\": " + value); };
  const std::string skipped = rng.next_double() < 0.5 ? "n" : "f0";  // cook_torrance takes n or f0, not both
  for (const NumericParameter& p : t.numeric) {
    if (t.model == ModelId::cook_torrance && p.name == skipped) continue;
    add(p.name, value_json(p, rng, p.name != "tangent_deg" && rng.next_double() < 0.3, how));
  }
  for (const auto& p : t.text)
    if (!p.choices.empty()) add(p.name, "\"" + p.choices[rng.next_u32() % p.choices.size()] + "\"");
  if (!t.lobe.empty()) {
    std::string lobes;
    const int count = 1 + int(rng.next_u32() % 3);
    for (int l = 0; l < count; ++l) lobes += (lobes.empty() ? "" : ", ") + random_lobe(t, rng, how);
    add("lobes", "[" + lobes + "]");
  }
  return R"({"name": ")" + name + R"(", "model": ")" + t.id + R"(", "params": {)" + params + "}}";
}

}  // namespace brdfbake::compiler
