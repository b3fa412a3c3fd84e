// Parameter tables of every model: names, defaults, valid ranges, and how the named
// parameters become the coefficient vector the evaluator reads. Definitions and names follow
// shared/reference/MODELS.md.
#include "model_parameters.h"

#include <cmath>
#include <sstream>

namespace brdfbake::compiler {
namespace {

// lo/hi inclusive unless the *_open flag is set.
const std::vector<ModelTable>& tables() {
  static const std::vector<ModelTable> all = {
      {"lambert", ModelId::lambert, {{"albedo", 0.8, 0, 1}}, {}},
      {"lewis", ModelId::lewis, {{"kd", 0.5, 0, 1}, {"ks", 0.5, 0, 1}, {"n", 100, 0, 1e6}}, {}},
      {"blinn", ModelId::blinn, {{"kd", 0.5, 0, 1}, {"ks", 0.5, 0, 1}, {"n", 100, 0, 1e6}}, {}},
      {"ward", ModelId::ward,
       {{"rho_d", 0.2, 0, 1}, {"rho_s", 0.3, 0, 1}, {"alpha_x", 0.15, 0.001, 1}, {"alpha_y", NAN, 0.001, 1}},
       {{"variant", "ward", {"ward", "duer", "balanced"}}}},
      {"cook_torrance", ModelId::cook_torrance,
       {{"kd", 0.2, 0, 1}, {"ks", 0.8, 0, 1}, {"m", 0.2, 0.001, 1}, {"n", 1.5, 1, 10}, {"f0", NAN, 0, 1}}, {}},
      {"merl", ModelId::merl, {}, {{"file", "", {}}}},
  };
  return all;
}

std::string range_text(const NumericParameter& p) {
  std::ostringstream s;
  s << "[" << p.lo << ", " << p.hi << "]";
  return s.str();
}

}  // namespace

const ModelTable* find_model_table(const std::string& id) {
  for (const ModelTable& t : tables())
    if (t.id == id) return &t;
  return nullptr;
}

std::string model_names() {
  std::string out;
  for (const ModelTable& t : tables()) out += (out.empty() ? "" : ", ") + t.id;
  return out;
}

void check_range(const NumericParameter& p, double v, const std::string& label) {
  if (!std::isfinite(v) || v < p.lo || v > p.hi) {
    std::ostringstream s;
    s << label << ": parameter '" << p.name << "' = " << v << " is out of range " << range_text(p);
    throw InputError(s.str());
  }
}

std::vector<double> coefficients_for(const ModelTable& t, const std::vector<ParameterValue>& given, const std::string& label) {
  auto value = [&](const std::string& name) -> const ParameterValue* {
    for (const ParameterValue& p : given)
      if (p.name == name) return &p;
    return nullptr;
  };
  auto number = [&](const std::string& name) {
    const ParameterValue* p = value(name);
    return (p && !p->values.empty()) ? p->values[0] : NAN;
  };
  switch (t.model) {
    case ModelId::lambert: return {number("albedo")};
    case ModelId::lewis:
    case ModelId::blinn: return {number("kd"), number("ks"), number("n")};
    case ModelId::ward: {
      const std::string v = value("variant")->text;
      const double variant = v == "ward" ? 0 : v == "duer" ? 1 : 2;
      return {number("rho_d"), number("rho_s"), number("alpha_x"), number("alpha_y"), variant};
    }
    case ModelId::cook_torrance: {
      const ParameterValue* f0 = value("f0");
      const ParameterValue* n = value("n");
      const bool use_f0 = f0 && !f0->defaulted;
      if (use_f0 && n && !n->defaulted) throw InputError(label + ": give either 'n' or 'f0', not both");
      return {number("kd"), number("ks"), number("m"), number("n"), use_f0 ? number("f0") : 0.0, use_f0 ? 1.0 : 0.0};
    }
    case ModelId::merl: return {};
  }
  throw InputError(label + ": model has no coefficient layout");
}

double azimuthal_period(const ModelTable& t, const std::vector<double>& c) {
  // Ward depends on hx², hy² only: turning both directions by π about the normal changes nothing.
  if (t.model == ModelId::ward && c[2] != c[3]) return kPi;
  return 2 * kPi;
}

}  // namespace brdfbake::compiler
