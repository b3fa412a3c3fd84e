// `brdfbake diff A B [--json]`: which materials two baked files add, remove, change or keep,
// and for a changed one what changed (model, parameters, settings, measured table) and how far
// its sampling moved. Exit status as diff(1): 0 same, 1 different, 2 trouble (main maps a
// throw to 2).
//
// The distance is the total variation ½ ∫ |p_A − p_B| dω between the two files' sampling
// densities (Material::pdf, exact), at the incident direction of each of A's slices, on a
// kGrid × kGrid grid of equal solid angle (cells of the equal-area disk, midpoint rule): 0 when
// the two sample alike, 1 when they never sample the same directions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/disk_map.h"
#include "brdfbake/models.h"
#include "brdfbake/runtime.h"
#include "commands.h"
#include "json_text.h"

namespace brdfbake::cli {
namespace {

constexpr int kGrid = 128;

struct Change {
  std::string what, old_value, new_value;  // e.g. "alpha_x", "0.1", "0.12"
};

struct MaterialDiff {
  std::string name;
  std::vector<Change> model, parameters, settings, measured;
  std::size_t nodes[2] = {}, leaves[2] = {}, bytes[2] = {};
  double worst_distance = 0, mean_distance = 0;
};

const fb::MaterialData& data_of(const Material& m) { return *flatbuffers::GetRoot<fb::MaterialData>(m.section_data()); }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string parameter_text(const fb::Parameter* p) {
  if (p == nullptr) return "(none)";
  if (p->text() != nullptr && p->text()->size() > 0) return p->text()->str();
  std::string out;
  if (p->values() != nullptr)
    for (flatbuffers::uoffset_t i = 0; i < p->values()->size(); ++i) out += (i ? "," : "") + number_text(p->values()->Get(i));
  if (p->values() != nullptr && p->values()->size() > 1) out = "[" + out + "]";
  return out + (p->defaulted() ? " (default)" : "");
}

std::map<std::string, std::string> parameters_of(const fb::MaterialData& d) {
  std::map<std::string, std::string> out;
  if (d.parameters() != nullptr)
    for (const fb::Parameter* p : *d.parameters()) out[p->name() ? p->name()->str() : ""] = parameter_text(p);
  return out;
}

std::map<std::string, std::string> settings_of(const fb::MaterialData& d) {
  const fb::BakeSettings* s = d.settings();
  if (s == nullptr) return {};
  return {{"slices", std::to_string(s->theta_slices())},
          {"phi_slices", std::to_string(s->phi_slices())},
          {"max_depth", std::to_string(s->max_depth())},
          {"n_max", number_text(s->n_max())},
          {"disk_map", fb::EnumNameDiskMap(s->disk_map())},
          {"image_resolution", std::to_string(s->image_resolution())}};
}

void compare_maps(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b, std::vector<Change>* out) {
  std::map<std::string, std::pair<std::string, std::string>> all;
  for (const auto& [k, v] : a) all[k].first = v;
  for (const auto& [k, v] : b) all[k].second = v;
  for (const auto& [k, v] : all)
    if (v.first != v.second) out->push_back({k, v.first.empty() ? "(none)" : v.first, v.second.empty() ? "(none)" : v.second});
}

// Total variation between a's and b's densities at incident direction wo.
double total_variation(const Material& a, const Material& b, const Vec3& wo) {
  const double cell = 2.0 / kGrid, solid_angle = 2 * cell * cell;  // equal-area: disk area π ↔ 2π sr
  double sum = 0;
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const double px = -1 + (i + 0.5) * cell, py = -1 + (j + 0.5) * cell;
      if (px * px + py * py >= 1) continue;
      const Dir d = disk_to_direction(DiskMap::equal_area, px, py);
      const Vec3 wi{float(d.x), float(d.y), float(d.z)};
      sum += std::fabs(double(a.pdf(wo, wi)) - double(b.pdf(wo, wi))) * solid_angle;
    }
  return 0.5 * sum;
}

// The measured table a material samples (none unless merl), which the file holds once for every
// material that names it.
models::Merl measured_table(const Material& m) {
  models::Merl out;
  m.brdf().visit([&](const auto& channels) {
    if constexpr (std::is_same_v<std::decay_t<decltype(channels)>, models::MerlChannels>) out = channels.table;
  });
  return out;
}

constexpr std::size_t kTableValues = 3 * models::kMerlChannelSize;

bool same_table(const models::Merl& a, const models::Merl& b) {
  if ((a.rgb == nullptr) != (b.rgb == nullptr) || (a.rgb_half == nullptr) != (b.rgb_half == nullptr)) return false;
  if (a.rgb != nullptr) return std::equal(a.rgb, a.rgb + kTableValues, b.rgb);
  return a.rgb_half == nullptr || std::equal(a.rgb_half, a.rgb_half + kTableValues, b.rgb_half);
}

std::string describe(const models::Merl& t) {
  if (t.rgb != nullptr) return std::to_string(kTableValues) + " values";
  return t.rgb_half != nullptr ? std::to_string(kTableValues) + " half-precision values" : std::string("(none)");
}

MaterialDiff compare(const Material& a, const Material& b, std::size_t bytes_a, std::size_t bytes_b) {
  MaterialDiff d;
  d.name = std::string(a.name());
  const fb::MaterialData &da = data_of(a), &db = data_of(b);
  if (da.model() != db.model()) d.model.push_back({"model", fb::EnumNameModel(da.model()), fb::EnumNameModel(db.model())});
  compare_maps(parameters_of(da), parameters_of(db), &d.parameters);
  compare_maps(settings_of(da), settings_of(db), &d.settings);
  const models::Merl ta = measured_table(a), tb = measured_table(b);
  if (!same_table(ta, tb))
    d.measured.push_back({"measured table", describe(ta), describe(tb) == describe(ta) ? "other values" : describe(tb)});
  for (std::size_t s = 0; s < a.slice_count(); ++s) d.nodes[0] += a.slice_info(s).node_count, d.leaves[0] += a.slice_info(s).leaf_count;
  for (std::size_t s = 0; s < b.slice_count(); ++s) d.nodes[1] += b.slice_info(s).node_count, d.leaves[1] += b.slice_info(s).leaf_count;
  d.bytes[0] = bytes_a, d.bytes[1] = bytes_b;
  for (std::size_t s = 0; s < a.slice_count(); ++s) {
    const SliceInfo info = a.slice_info(s);
    const Vec3 wo{std::sin(info.theta) * std::cos(info.phi), std::sin(info.theta) * std::sin(info.phi), std::cos(info.theta)};
    const double tv = total_variation(a, b, wo);
    d.worst_distance = std::max(d.worst_distance, tv);
    d.mean_distance += tv / double(a.slice_count());
  }
  return d;
}

// The stored bytes of each material's section, by name: what "the same content" compares.
std::map<std::string, std::size_t> index_of(const Library& lib) {
  std::map<std::string, std::size_t> out;
  for (std::size_t i = 0; i < lib.size(); ++i) out[std::string(lib.material(i).name())] = i;
  return out;
}

bool same_content(const Material& a, const Material& b) {
  return a.section_size() == b.section_size() && std::equal(a.section_data(), a.section_data() + a.section_size(), b.section_data()) &&
         same_table(measured_table(a), measured_table(b));
}

std::string changes_json(const char* key, const std::vector<Change>& changes) {
  std::string out = json_string(key) + ": [";
  for (std::size_t i = 0; i < changes.size(); ++i)
    out += (i ? ", " : "") + std::string("{\"name\": ") + json_string(changes[i].what) + ", \"old\": " + json_string(changes[i].old_value) +
           ", \"new\": " + json_string(changes[i].new_value) + "}";
  return out + "]";
}

std::string names_json(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + json_string(names[i]);
  return out + "]";
}

void print_json(const std::vector<std::string>& added, const std::vector<std::string>& removed, const std::vector<std::string>& unchanged,
                const std::vector<MaterialDiff>& changed) {
  std::printf("{\"added\": %s, \"removed\": %s, \"unchanged\": %s, \"changed\": [", names_json(added).c_str(), names_json(removed).c_str(),
              names_json(unchanged).c_str());
  for (std::size_t i = 0; i < changed.size(); ++i) {
    const MaterialDiff& d = changed[i];
    std::printf("%s{\"name\": %s, %s, %s, %s, %s, \"nodes\": [%zu, %zu], \"leaves\": [%zu, %zu], \"bytes\": [%zu, %zu], "
                "\"distance\": {\"measure\": \"total variation, %dx%d equal-area grid\", \"worst\": %.6g, \"mean\": %.6g}}",
                i ? ", " : "", json_string(d.name).c_str(), changes_json("model", d.model).c_str(), changes_json("parameters", d.parameters).c_str(),
                changes_json("settings", d.settings).c_str(), changes_json("measured", d.measured).c_str(), d.nodes[0], d.nodes[1],
                d.leaves[0], d.leaves[1], d.bytes[0], d.bytes[1], kGrid, kGrid, d.worst_distance, d.mean_distance);
  }
  std::printf("]}\n");
}

void print_table(const std::vector<std::string>& added, const std::vector<std::string>& removed, const std::vector<std::string>& unchanged,
                 const std::vector<MaterialDiff>& changed) {
  std::printf("%-10s %s\n", "status", "material");
  for (const auto& n : added) std::printf("%-10s %s\n", "added", n.c_str());
  for (const auto& n : removed) std::printf("%-10s %s\n", "removed", n.c_str());
  for (const auto& d : changed) {
    std::printf("%-10s %s\n", "changed", d.name.c_str());
    for (const auto* list : {&d.model, &d.parameters, &d.settings, &d.measured})
      for (const Change& c : *list) std::printf("%-10s   %s: %s -> %s\n", "", c.what.c_str(), c.old_value.c_str(), c.new_value.c_str());
    std::printf("%-10s   nodes %zu -> %zu, leaves %zu -> %zu, bytes %zu -> %zu\n", "", d.nodes[0], d.nodes[1], d.leaves[0], d.leaves[1],
                d.bytes[0], d.bytes[1]);
    std::printf("%-10s   sampling moved: total variation worst %.4g, mean %.4g over A's slices (%dx%d equal-area grid)\n", "",
                d.worst_distance, d.mean_distance, kGrid, kGrid);
  }
  for (const auto& n : unchanged) std::printf("%-10s %s\n", "unchanged", n.c_str());
}

}  // namespace

int run_diff(const DiffArgs& args) {
  Library a, b;
  std::string error;
  if (!a.open(args.a, &error)) throw std::runtime_error(error);
  if (!b.open(args.b, &error)) throw std::runtime_error(error);
  const auto ia = index_of(a), ib = index_of(b);
  std::vector<std::string> added, removed, unchanged;
  std::vector<MaterialDiff> changed;
  for (const auto& [name, i] : ia) {
    const auto it = ib.find(name);
    if (it == ib.end()) {
      removed.push_back(name);
    } else if (same_content(a.material(i), b.material(it->second))) {
      unchanged.push_back(name);
    } else {
      changed.push_back(compare(a.material(i), b.material(it->second), a.stored_section_size(i), b.stored_section_size(it->second)));
    }
  }
  for (const auto& [name, i] : ib)
    if (!ia.count(name)) added.push_back(name);
  if (args.json) {
    print_json(added, removed, unchanged, changed);
  } else {
    print_table(added, removed, unchanged, changed);
  }
  return added.empty() && removed.empty() && changed.empty() ? 0 : 1;
}

}  // namespace brdfbake::cli
