// The models a material library may name, with their parameters: names, defaults, valid
// ranges and a one-line doc each (what `brdfbake models` prints). The evaluators themselves
// are in runtime/include/brdfbake/models/; the definitions follow shared/reference/MODELS.md.
#pragma once

#include <string>
#include <vector>

#include "brdfbake/models.h"

namespace brdfbake::compiler {

struct NumericParameter {
  std::string name;
  double default_value;  // NaN: no plain default (alpha_y and nv copy alpha_x and nu; f0 means "use n")
  double lo, hi;         // inclusive valid range; a number or, except where noted, an RGB triple
  std::string doc;       // what it is, in which unit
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
  // Whether its albedo stays at or below 1 over its whole parameter range, with the measured
  // worst case where it does not (README.md's model table; tests/energy_test.cpp checks the
  // models said to conserve).
  std::string energy;
};

// Every model, in the order `brdfbake models` lists them.
const std::vector<ModelTable>& model_tables();
const ModelTable* find_model_table(const std::string& id);

}  // namespace brdfbake::compiler
