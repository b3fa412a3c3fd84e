// Per-model parameter tables (names, defaults, ranges) and the coefficient layouts.
#pragma once

#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::compiler {

struct NumericParameter {
  std::string name;
  double default_value;  // NaN: no plain default (alpha_y takes alpha_x; f0 means "use n")
  double lo, hi;         // inclusive valid range
};

struct TextParameter {
  std::string name;
  std::string default_value;
  std::vector<std::string> choices;  // empty: any text (a path)
};

struct ModelTable {
  std::string id;
  ModelId model;
  std::vector<NumericParameter> numeric;
  std::vector<TextParameter> text;
};

const ModelTable* find_model_table(const std::string& id);
std::string model_names();
void check_range(const NumericParameter& p, double v, const std::string& label);
// Coefficient vector of a material whose parameters (defaults filled in) are `given`.
std::vector<double> coefficients_for(const ModelTable& t, const std::vector<ParameterValue>& given, const std::string& label);
// Period in azimuth of the model's dependence on wo's azimuth (2π if it has no symmetry).
double azimuthal_period(const ModelTable& t, const std::vector<double>& coefficients);

}  // namespace brdfbake::compiler
