// From named parameters to the evaluators' coefficient layouts (the tables themselves are in
// brdfbake/compiler/model_catalogue.h).
#pragma once

#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"
#include "brdfbake/compiler/model_catalogue.h"

namespace brdfbake::compiler {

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
