// Material library reader: FlatBuffers' own JSON parser turns the file into a FlexBuffer (it
// reports syntax errors with line numbers), then every entry is checked against the model
// tables. Anything unknown, out of range or duplicated is an error, never a warning.
#include "brdfbake/compiler/material_library.h"

#include <flatbuffers/flexbuffers.h>
#include <flatbuffers/idl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "brdfbake/compiler/merl_file.h"
#include "library/model_parameters.h"

namespace brdfbake::compiler {
namespace {

// Azimuth resolution of anisotropic materials when none is given: 22.5° steps.
constexpr int kDefaultPhiSlices = 16;

using flexbuffers::Map;
using flexbuffers::Reference;

std::vector<std::string> keys_of(const Map& m) {
  std::vector<std::string> out;
  const auto keys = m.Keys();
  for (size_t i = 0; i < keys.size(); ++i) out.emplace_back(keys[i].AsKey());
  return out;
}

void require_known_keys(const Map& m, const std::set<std::string>& allowed, const std::string& label, const char* what) {
  for (const std::string& k : keys_of(m))
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(label + ": unknown " + what + " '" + k + "' (expected one of: " + list + ")");
    }
}

// Whether the key is there at all: a key given as null is given (and then fails its type
// check), not a default (flexbuffers answers Null for absent keys and null values alike).
bool has(const Map& m, const char* key) {
  const auto keys = m.Keys();
  for (size_t i = 0; i < keys.size(); ++i)
    if (std::strcmp(keys[i].AsKey(), key) == 0) return true;
  return false;
}

double number(const Reference& r, const std::string& label, const std::string& key) {
  if (!r.IsNumeric()) throw InputError(label + ": '" + key + "' must be a number");
  return r.AsDouble();
}

int integer_in(const Reference& r, const std::string& label, const std::string& key, int lo, int hi) {
  const double v = number(r, label, key);
  if (v != std::floor(v) || v < lo || v > hi)
    throw InputError(label + ": '" + key + "' = " + r.ToString() + " must be a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return static_cast<int>(v);
}

// Reads the settings keys present in `m` over `s`.
void read_settings(const Map& m, BakeSettings* s, const std::string& label) {
  if (has(m, "slices")) s->theta_slices = integer_in(m["slices"], label, "slices", 1, 1024);
  if (has(m, "phi_slices")) s->phi_slices = integer_in(m["phi_slices"], label, "phi_slices", 1, 256);
  if (has(m, "max_depth")) s->max_depth = integer_in(m["max_depth"], label, "max_depth", 0, 8);
  if (has(m, "disk_map")) {
    if (!m["disk_map"].IsString()) throw InputError(label + ": 'disk_map' must be a string");
    s->disk_map = m["disk_map"].AsString().str();
  }
  if (s->disk_map != "projected" && s->disk_map != "equal_area")
    throw InputError(label + ": 'disk_map' = '" + s->disk_map + "' is not one of: equal_area, projected");
  if (has(m, "n_max")) {
    s->n_max = number(m["n_max"], label, "n_max");
    if (!valid_n_max(s->n_max)) throw InputError(label + ": 'n_max' must be in (1, 1000]");
  }
  if (has(m, "measured_precision")) {
    if (!m["measured_precision"].IsString()) throw InputError(label + ": 'measured_precision' must be a string");
    s->measured_precision = m["measured_precision"].AsString().str();
  }
  if (s->measured_precision != "float" && s->measured_precision != "half")
    throw InputError(label + ": 'measured_precision' = '" + s->measured_precision + "' is not one of: float, half");
}

void apply(const SettingOverrides& o, BakeSettings* s) {
  if (o.theta_slices) s->theta_slices = *o.theta_slices;
  if (o.max_depth) s->max_depth = *o.max_depth;
  if (o.n_max) {
    if (!valid_n_max(*o.n_max)) throw InputError("n_max override " + std::to_string(*o.n_max) + " is not in (1, 1000]");
    s->n_max = *o.n_max;
  }
  if (o.phi_slices) s->phi_slices = *o.phi_slices;
  if (o.disk_map) s->disk_map = *o.disk_map;
  if (o.measured_precision) s->measured_precision = *o.measured_precision;
}

// A number or an RGB triple [r, g, b], each component in the parameter's range.
std::vector<double> read_value(const Reference& r, const NumericParameter& p, const std::string& label, const std::string& name,
                               bool rgb_allowed) {
  if (r.IsNumeric()) {
    const double x = r.AsDouble();
    check_range(p, x, label, name, -1);
    return {x};
  }
  if (rgb_allowed && r.IsVector()) {
    const auto v = r.AsVector();
    if (v.size() != 3) throw InputError(label + ": parameter '" + name + "' must be a number or an RGB triple [r, g, b]");
    std::vector<double> out;
    for (size_t k = 0; k < 3; ++k) {
      if (!v[k].IsNumeric()) throw InputError(label + ": parameter '" + name + "'[" + std::to_string(k) + "] must be a number");
      out.push_back(v[k].AsDouble());
      check_range(p, out.back(), label, name, static_cast<int>(k));
    }
    return out;
  }
  throw InputError(label + ": parameter '" + name + "' must be a number" + (rgb_allowed ? " or an RGB triple [r, g, b]" : ""));
}

// Parameters that fix geometry shared by every channel (a tangent direction) stay scalar.
bool rgb_allowed(const std::string& name) { return name != "tangent_deg"; }

void read_lobes(const ModelTable& table, const Map* params, const std::string& label, std::vector<ParameterValue>* out) {
  const bool given = params && has(*params, "lobes");
  if (given && !(*params)["lobes"].IsVector()) throw InputError(label + ": parameter 'lobes' must be an array of lobe objects");
  const size_t count = given ? (*params)["lobes"].AsVector().size() : 1;
  std::set<std::string> allowed;
  for (const auto& f : table.lobe) allowed.insert(f.name);
  for (size_t i = 0; i < count; ++i) {
    const std::string prefix = "lobes[" + std::to_string(i) + "]";
    Map lobe = Map::EmptyMap();
    if (given) {
      const Reference r = (*params)["lobes"].AsVector()[i];
      if (!r.IsMap()) throw InputError(label + ": parameter '" + prefix + "' must be an object {cx, cy, cz, n, rho_s}");
      lobe = r.AsMap();
      require_known_keys(lobe, allowed, label + ": " + prefix, "lobe field");
    }
    for (const NumericParameter& f : table.lobe) {
      const std::string name = prefix + "." + f.name;
      ParameterValue v{name, {f.default_value}, {}, true};
      if (has(lobe, f.name.c_str())) v.values = read_value(lobe[f.name.c_str()], f, label, name, true), v.defaulted = false;
      out->push_back(v);
    }
  }
}

std::vector<ParameterValue> read_parameters(const ModelTable& table, const Map* params, const Map& entry,
                                            const std::string& label) {
  std::set<std::string> allowed;
  for (const auto& p : table.numeric) allowed.insert(p.name);
  for (const auto& p : table.text) allowed.insert(p.name);
  if (!table.lobe.empty()) allowed.insert("lobes");
  if (params) require_known_keys(*params, allowed, label, ("parameter of model '" + table.id + "'").c_str());

  std::vector<ParameterValue> out;
  auto given = [&](const std::string& name) -> const ParameterValue* {
    for (const ParameterValue& p : out)
      if (p.name == name) return &p;
    return nullptr;
  };
  for (const NumericParameter& p : table.numeric) {
    ParameterValue v{p.name, {}, {}, false};
    if (params && has(*params, p.name.c_str())) {
      v.values = read_value((*params)[p.name.c_str()], p, label, p.name, rgb_allowed(p.name));
    } else {
      v.defaulted = true;
      if (!std::isnan(p.default_value)) {
        v.values = {p.default_value};
      } else if (p.name == "alpha_y") {
        v.values = given("alpha_x")->values;  // isotropic unless given
      } else if (p.name == "nv") {
        v.values = given("nu")->values;
      } else {
        v.values = {0.04};  // cook_torrance f0: unused unless given
      }
    }
    out.push_back(v);
  }
  if (!table.lobe.empty()) read_lobes(table, params, label, &out);
  for (const TextParameter& p : table.text) {
    ParameterValue v{p.name, {}, p.default_value, true};
    const bool in_params = params && has(*params, p.name.c_str());
    if (in_params || has(entry, p.name.c_str())) {
      const Reference r = in_params ? (*params)[p.name.c_str()] : entry[p.name.c_str()];
      if (!r.IsString()) throw InputError(label + ": parameter '" + p.name + "' must be a string");
      v.text = r.AsString().str();
      v.defaulted = false;
    }
    if (!p.choices.empty()) {
      bool ok = false;
      std::string list;
      for (const auto& c : p.choices) ok |= (c == v.text), list += (list.empty() ? "" : ", ") + c;
      if (!ok) throw InputError(label + ": parameter '" + p.name + "' = '" + v.text + "' is not one of: " + list);
    } else if (v.text.empty()) {
      throw InputError(label + ": parameter '" + p.name + "' is required");
    }
    out.push_back(v);
  }
  out.shrink_to_fit();  // held for every material through the whole bake
  return out;
}

std::array<std::uint64_t, 2> digest_of(const std::vector<float>& table) {
  const XXH128_hash_t h = XXH3_128bits(table.data(), table.size() * sizeof(float));
  return {h.low64, h.high64};
}

MaterialSpec read_material(const Reference& r, size_t index, const BakeSettings& defaults, const SettingOverrides& overrides,
                           const std::string& path) {
  std::string label = path + ": materials[" + std::to_string(index) + "]";
  if (!r.IsMap()) throw InputError(label + ": entry must be an object");
  const Map m = r.AsMap();
  if (!has(m, "name") || !m["name"].IsString() || m["name"].AsString().length() == 0)
    throw InputError(label + ": entry needs a non-empty string 'name'");
  MaterialSpec spec;
  spec.name = m["name"].AsString().str();
  label += " '" + spec.name + "'";
  spec.label = label;
  require_known_keys(m, {"name", "model", "params", "file", "slices", "phi_slices", "max_depth", "n_max", "disk_map", "measured_precision"}, label,
                    "key");
  if (!has(m, "model") || !m["model"].IsString()) throw InputError(label + ": entry needs a string 'model'");
  spec.model_name = m["model"].AsString().str();
  const ModelTable* table = find_model_table(spec.model_name);
  if (!table) throw InputError(label + ": unknown model '" + spec.model_name + "' (known: " + model_names() + ")");
  spec.model = table->model;
  if (has(m, "measured_precision") && spec.model != ModelId::merl) throw InputError(label + ": 'measured_precision' is only for merl materials");
  if (has(m, "file") && spec.model != ModelId::merl) throw InputError(label + ": 'file' is only for merl materials");
  Map params = Map::EmptyMap();
  const bool has_params = has(m, "params");
  if (has_params) {
    if (!m["params"].IsMap()) throw InputError(label + ": 'params' must be an object");
    params = m["params"].AsMap();
  }
  spec.parameters = read_parameters(*table, has_params ? &params : nullptr, m, label);
  spec.coefficients = coefficients_for(*table, spec.parameters, label);
  spec.settings = defaults;
  read_settings(m, &spec.settings, label);
  apply(overrides, &spec.settings);
  if (spec.model == ModelId::merl) {
    const std::filesystem::path file(spec.parameters[0].text);
    const std::filesystem::path base = std::filesystem::path(path).parent_path();
    spec.measured_path = file.is_absolute() ? file.string() : (base / file).string();
    spec.measured_half = spec.settings.measured_precision == "half";
    spec.measured_rgb = read_merl_file(spec.measured_path, label);
    if (spec.measured_half) round_table_to_half(&spec.measured_rgb, spec.measured_path, label);
    spec.measured_digest = digest_of(spec.measured_rgb);
  }
  const BrdfModel brdf = make_brdf(spec);
  const AzimuthSymmetry symmetry = azimuth_symmetry(*table, spec.parameters, brdf);
  if (symmetry.period < 2 * kPi || symmetry.mirror) {
    if (!overrides.phi_slices && !has(m, "phi_slices") && spec.settings.phi_slices == 1)
      spec.settings.phi_slices = kDefaultPhiSlices;
  } else {
    spec.settings.phi_slices = 1;  // an isotropic model needs one azimuth
  }
  spec.azimuths = AzimuthSlices::for_resolution(symmetry, spec.settings.phi_slices);
  spec.disk_map = spec.settings.disk_map == "projected" ? DiskMap::projected : DiskMap::equal_area;
  if (spec.disk_map == DiskMap::projected && unbounded_at_rim(brdf))
    throw InputError(label + ": f_r is unbounded at the horizon; the projected disk map cannot bound it (use equal_area)");
  return spec;
}

}  // namespace

std::vector<MaterialSpec> load_material_library(const std::string& path, const SettingOverrides& overrides, MeasuredTables tables) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open material library");
  std::stringstream text;
  text << in.rdbuf();
  flatbuffers::Parser parser;
  flexbuffers::Builder fbb;
  if (!parser.ParseFlexBuffer(text.str().c_str(), path.c_str(), &fbb)) throw InputError(path + ": invalid JSON: " + parser.error_);
  if (fbb.HasDuplicateKeys()) throw InputError(path + ": an object has the same key twice");
  const Reference root = flexbuffers::GetRoot(fbb.GetBuffer());
  if (!root.IsMap()) throw InputError(path + ": the library must be a JSON object");
  const Map top = root.AsMap();
  require_known_keys(top, {"defaults", "materials"}, path, "top-level key");

  BakeSettings defaults;
  if (has(top, "defaults")) {
    if (!top["defaults"].IsMap()) throw InputError(path + ": 'defaults' must be an object");
    const Map d = top["defaults"].AsMap();
    require_known_keys(d, {"slices", "phi_slices", "max_depth", "n_max", "disk_map", "measured_precision"}, path + ": defaults", "key");
    read_settings(d, &defaults, path + ": defaults");
  }
  if (!has(top, "materials") || !top["materials"].IsVector()) throw InputError(path + ": needs a 'materials' array");
  const auto list = top["materials"].AsVector();
  if (list.size() == 0) throw InputError(path + ": 'materials' is empty");
  std::vector<MaterialSpec> specs;
  specs.reserve(list.size());
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    MaterialSpec spec = read_material(list[i], i, defaults, overrides, path);
    if (!names.insert(spec.name).second) throw InputError(spec.label + ": duplicate material name");
    if (tables == MeasuredTables::checked) std::vector<float>().swap(spec.measured_rgb);
    specs.push_back(std::move(spec));
  }
  return specs;
}

std::vector<float> load_measured_table(const MaterialSpec& spec) {
  if (spec.model != ModelId::merl) return {};
  std::vector<float> table = read_merl_file(spec.measured_path, spec.label);
  if (spec.measured_half) round_table_to_half(&table, spec.measured_path, spec.label);
  if (digest_of(table) != spec.measured_digest)
    throw InputError(spec.label + ": measured file " + spec.measured_path + " changed after the library was read");
  return table;
}

AzimuthSlices AzimuthSlices::for_resolution(const AzimuthSymmetry& s, int full_circle) {
  AzimuthSlices out;
  out.symmetry = s;
  if (full_circle <= 1) return out;
  // The same angular step as full_circle slices over 2π, over the cell the symmetry leaves.
  const double cell = s.mirror ? s.period / 2 : s.period;
  const int steps = static_cast<int>(std::ceil(full_circle * cell / (2 * kPi) - 1e-9));
  out.count = s.mirror ? std::max(steps, 1) + 1 : std::max(steps, 1);
  return out;
}

double AzimuthSlices::azimuth(int p) const {
  if (count <= 1) return symmetry.origin;
  const double step = symmetry.mirror ? symmetry.period / 2 / (count - 1) : symmetry.period / count;
  return symmetry.origin + p * step;
}

BrdfModel make_brdf(const MaterialSpec& spec, const std::vector<float>& measured) {
  BrdfModel m;
  if (!BrdfModel::from_coefficients(spec.model, spec.coefficients.data(), spec.coefficients.size(),
                                    measured.empty() ? nullptr : measured.data(), &m))
    throw InputError(spec.label + ": parameters do not make a valid model");
  return m;
}

bool unbounded_at_rim(const BrdfModel& brdf) {
  // f at cos θi = 1e-8 against f at 1e-5, over a fan of wo and of azimuths: a smooth bounded f
  // barely changes over that step, f ~ cos^-a grows by 10^(3a) (Ward a = 1/2: ×31;
  // Minnaert k = 0.95: ×1.4).
  for (double theta_o : {0.0, 0.5, 1.0, 1.3, 1.5}) {
    const Dir wo{std::sin(theta_o), 0.0, std::cos(theta_o)};
    for (int k = 0; k < 16; ++k) {
      const double phi = k * kPi / 8;
      auto at = [&](double z) {
        const double r = std::sqrt(1 - z * z);
        return brdf.eval_luminance(Dir{r * std::cos(phi), r * std::sin(phi), z}, wo);
      };
      const double near = at(1e-8), far = at(1e-5);
      if (near > 1.1 * far + 1e-12) return true;
    }
  }
  return false;
}

std::vector<MaterialSpec> select_materials(const std::vector<MaterialSpec>& materials, const std::vector<std::string>& names,
                                           const std::string& what) {
  const std::set<std::string> wanted(names.begin(), names.end());
  for (const std::string& name : wanted)
    if (std::none_of(materials.begin(), materials.end(), [&](const MaterialSpec& m) { return m.name == name; }))
      throw InputError(what + ": the library has no material '" + name + "'");
  std::vector<MaterialSpec> out;
  for (const MaterialSpec& m : materials)
    if (wanted.count(m.name)) out.push_back(m);
  return out;
}

std::vector<std::string> read_scene_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::size_t first = s.find_first_not_of(" \t\r\n");
  std::vector<std::string> names;
  if (first != std::string::npos && s[first] == '[') {
    flatbuffers::Parser parser;
    flexbuffers::Builder fbb;
    if (!parser.ParseFlexBuffer(s.c_str(), path.c_str(), &fbb)) throw InputError(path + ": invalid JSON: " + parser.error_);
    const Reference root = flexbuffers::GetRoot(fbb.GetBuffer());
    const auto list = root.AsVector();
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsString()) throw InputError(path + ": entry " + std::to_string(i) + " is not a string (a material name)");
      names.push_back(list[i].AsString().str());
    }
    return names;
  }
  std::istringstream lines(s);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
    if (a != std::string::npos) names.push_back(line.substr(a, b - a + 1));
  }
  return names;
}

}  // namespace brdfbake::compiler
