// Random valid material-library entries drawn from the model catalogue's ranges: what the fuzz
// tests and the bound campaign (tools/bound_campaign.cpp) feed the compiler.
#pragma once

#include <string>

#include "brdfbake/compiler/model_catalogue.h"
#include "brdfbake/random.h"

namespace brdfbake::compiler {

// How values are drawn: uniform in each range, exponents (ranges from ≥ 0 up to ≥ 1000)
// log-uniform up to `exponent_cap`; numeric parameters other than tangent_deg are RGB triples
// 30 % of the time; Lafortune takes 1–3 lobes.
struct RandomDraw {
  bool range_ends = false;    // each range's ends a third of the time, exponents up to the range's top
  double exponent_cap = 1e4;  // unless range_ends (sharper lobes need deeper trees for bounded trials)
  // One parameter (a lobe field for Lafortune) drawn log-uniformly from [band_lo, band_hi]
  // instead, as one number: a campaign's band. Empty: none.
  std::string band;
  double band_lo = 0, band_hi = 0;
};

// A JSON library entry {"name": name, "model": t.id, "params": {...}} that loads without error.
std::string random_material_entry(const ModelTable& t, const std::string& name, detail::Pcg32& rng, const RandomDraw& how = {});

}  // namespace brdfbake::compiler
