// The material library a bake starts from: JSON (format in README.md), parsed with the
// FlatBuffers JSON parser into FlexBuffers and validated entry by entry.
#pragma once

#include <array>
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
  int phi_slices = 1;      // incident azimuths over the full circle (anisotropic materials only;
                           // the model's symmetry divides what is stored, see AzimuthSlices)
  int max_depth = 5;       // quadtree depth limit (paper default 5)
  double n_max = 2.0;      // split while n_max · I / V < 1 (paper default 2)
  std::string disk_map = "equal_area";  // or "projected", the paper's map (runtime/.../disk_map.h)
  std::string measured_precision = "float";  // or "half": a merl table stored in IEEE half precision
  // After the split, sibling leaves merge back into their parent, cheapest first, while a
  // slice's envelope (its mean trials) grows by at most this share and stays within n_max of
  // its integral (tree/quadtree_builder.cpp). Not a library key: 0 (no merging) is for tests.
  double merge_budget = 0.02;
};

// n_max's range, (1, 1000]: at 1 no leaf could ever stop splitting; NaN is refused.
inline bool valid_n_max(double n_max) { return n_max > 1 && n_max <= 1000; }

// Settings given on the command line; each overrides every material's value.
struct SettingOverrides {
  std::optional<int> theta_slices, phi_slices, max_depth;
  std::optional<double> n_max;
  std::optional<std::string> disk_map, measured_precision;
};

// One parameter as the library gave it, or its default.
struct ParameterValue {
  std::string name;
  std::vector<double> values;
  std::string text;
  bool defaulted = false;
};

// How f depends on wo's azimuth φ: unchanged when both directions turn by `period`, and with
// `mirror` also when both are mirrored across the azimuth `origin`.
struct AzimuthSymmetry {
  double period = 2 * kPi;
  bool mirror = false;
  double origin = 0;
};

// The incident azimuths a material's slices are baked for: `count` of them over one
// symmetry cell — [0, period) without a mirror, [0, period/2] (both ends) with one — from origin.
struct AzimuthSlices {
  AzimuthSymmetry symmetry;
  int count = 1;
  static AzimuthSlices for_resolution(const AzimuthSymmetry& s, int full_circle);
  double azimuth(int p) const;
};

struct MaterialSpec {
  std::string name;
  std::string model_name;
  ModelId model = ModelId::lambert;
  std::vector<double> coefficients;   // evaluator layout (runtime/include/brdfbake/models/*.h)
  std::vector<ParameterValue> parameters;
  BakeSettings settings;
  AzimuthSlices azimuths;             // incident azimuths baked (one for isotropic materials)
  DiskMap disk_map = DiskMap::equal_area;  // resolved from settings.disk_map
  std::string measured_path;          // merl: resolved path of the measured file
  std::vector<float> measured_rgb;    // merl: the loaded table (empty if let go: MeasuredTables),
                                      // rounded to half precision where measured_half
  bool measured_half = false;         // merl with settings.measured_precision "half"
  std::array<std::uint64_t, 2> measured_digest{};  // merl: XXH3-128 of the table's values
  std::string label;                  // "FILE: materials[i] 'name'" for messages
};

// What load_material_library keeps of a measured table: `loaded`, the table in its spec;
// `checked`, its digest only (the table is read, validated and let go), so that a bake, which
// reads each table again when it bakes its material (load_measured_table), holds the tables in
// flight rather than the library's.
enum class MeasuredTables { loaded, checked };

// Reads and validates the library at `path`; throws InputError naming the file, the entry and
// the problem. Measured files are read and checked too.
std::vector<MaterialSpec> load_material_library(const std::string& path, const SettingOverrides& overrides,
                                                MeasuredTables tables = MeasuredTables::loaded);

// spec's measured table read again from its file (none for an analytic model), which must hold
// the values it held when the library was loaded (else InputError naming the material and the file).
std::vector<float> load_measured_table(const MaterialSpec& spec);

// The materials named, in the library's order. Throws InputError naming `what` (e.g.
// "--only") and the first name the library lacks.
std::vector<MaterialSpec> select_materials(const std::vector<MaterialSpec>& materials, const std::vector<std::string>& names,
                                           const std::string& what);

// The material names a scene file lists: a JSON array of strings, or one name a line (blank
// lines ignored, surrounding spaces trimmed). Throws InputError naming the file and the problem.
std::vector<std::string> read_scene_file(const std::string& path);

// Evaluator of a parsed material (borrows `measured`, its table, or spec.measured_rgb).
BrdfModel make_brdf(const MaterialSpec& spec, const std::vector<float>& measured);
inline BrdfModel make_brdf(const MaterialSpec& spec) { return make_brdf(spec, spec.measured_rgb); }

// True when f_r grows without bound as wi approaches the horizon for some wo (Ward, Ward–Dür):
// the projected disk map cannot bound such a material. Probes the rim numerically.
bool unbounded_at_rim(const BrdfModel& brdf);

}  // namespace brdfbake::compiler
