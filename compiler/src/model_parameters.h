// Per-model parameter tables (names, defaults, ranges) and the coefficient layouts.
#pragma once

#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::compiler {

struct NumericParameter {
  std::string name;
  double default_value;  // NaN: no plain default (alpha_y and nv copy alpha_x and nu; f0 means "use n")
  double lo, hi;         // inclusive valid range
  std::string doc;       // one line: what it is, in which unit
};

struct TextParameter {
  std::string name;
  std::string default_value;
  std::vector<std::string> choices;  // empty: any text (a path)
  std::string doc;
};

struct ModelTable {
  std::string id;
  ModelId model;
  std::string doc;                          // the model in one line
  std::vector<NumericParameter> numeric;
  std::vector<TextParameter> text;
  std::vector<NumericParameter> lobe;       // lafortune: the fields of each entry of "lobes"
};

const std::vector<ModelTable>& model_tables();
const ModelTable* find_model_table(const std::string& id);
std::string model_names();
std::string range_text(const NumericParameter& p);
// Throws naming the parameter (and the RGB component, when `component` >= 0).
void check_range(const NumericParameter& p, double v, const std::string& label, const std::string& name, int component);
// Coefficient vector of a material whose parameters (defaults filled in) are `given`: one
// block per channel, three when any parameter is an RGB triple.
std::vector<double> coefficients_for(const ModelTable& t, const std::vector<ParameterValue>& given, const std::string& label);
// Symmetry of the model's dependence on wo's azimuth (period 2π and no mirror if it has none).
AzimuthSymmetry azimuth_symmetry(const ModelTable& t, const std::vector<ParameterValue>& given, const BrdfModel& brdf);

}  // namespace brdfbake::compiler
