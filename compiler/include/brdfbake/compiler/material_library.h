// The material library a bake starts from: JSON (format in README.md), parsed with the
// FlatBuffers JSON parser into FlexBuffers and validated entry by entry.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "brdfbake/disk_map.h"
#include "brdfbake/models.h"

namespace brdfbake::compiler {

// A library or input problem; what() names the file, the entry and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BakeSettings {
  int theta_slices = 90;   // incident elevations (the paper: 60 or 90)
  int phi_slices = 1;      // incident azimuths (anisotropic materials only)
  int max_depth = 5;       // quadtree depth limit (paper default 5)
  double n_max = 2.0;      // split while n_max · I / V < 1 (paper default 2)
  std::string disk_map = "equal_area";  // or "projected", the paper's map (runtime/.../disk_map.h)
};

// Settings given on the command line; each overrides every material's value.
struct SettingOverrides {
  std::optional<int> theta_slices, phi_slices, max_depth;
  std::optional<double> n_max;
  std::optional<std::string> disk_map;
};

// One parameter as the library gave it, or its default.
struct ParameterValue {
  std::string name;
  std::vector<double> values;
  std::string text;
  bool defaulted = false;
};

struct MaterialSpec {
  std::string name;
  std::string model_name;
  ModelId model = ModelId::lambert;
  std::vector<double> coefficients;   // evaluator layout (runtime/include/brdfbake/models/*.h)
  std::vector<ParameterValue> parameters;
  BakeSettings settings;
  double phi_period = 2 * kPi;        // azimuthal period of the model's anisotropy
  DiskMap disk_map = DiskMap::equal_area;  // resolved from settings.disk_map
  std::string measured_path;          // merl: resolved path of the measured file
  std::vector<float> measured_rgb;    // merl: the loaded table
  std::string label;                  // "FILE: materials[i] 'name'" for messages
};

// Reads and validates the library at `path`; throws InputError naming the file, the entry and
// the problem. Measured files are loaded and checked too.
std::vector<MaterialSpec> load_material_library(const std::string& path, const SettingOverrides& overrides);

// Evaluator of a parsed material (borrows spec.measured_rgb).
BrdfModel make_brdf(const MaterialSpec& spec);

// True when f_r grows without bound as wi approaches the horizon for some wo (Ward, Ward–Dür):
// the projected disk map cannot bound such a material. Probes the rim numerically.
bool unbounded_at_rim(const BrdfModel& brdf);

}  // namespace brdfbake::compiler
