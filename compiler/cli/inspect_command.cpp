#include <flatbuffers/flexbuffers.h>
#include <flatbuffers/idl.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/runtime.h"
#include "commands.h"
#include "output/baked_file_reader.h"
#include "json_text.h"

namespace brdfbake::cli {
namespace {

struct MaterialFigures {
  std::string name, model;
  int theta_slices = 0, phi_slices = 0;
  std::size_t nodes = 0, leaves = 0, stored_bytes = 0, raw_bytes = 0;
  double mean_trials = 0, max_trials = 0, albedo_min = 0, albedo_max = 0;
  int slices_over_n_max = 0;   // slices whose mean trials exceed n_max (depth limit reached)
  double bake_seconds = -1;    // from the timings file, -1 when unknown
  std::uint64_t hash = 0, evaluations = 0;
};

// Bake times recorded by `bake` next to the file, or an empty map.
flexbuffers::Map read_timings(const std::string& path, std::vector<std::uint8_t>* storage) {
  std::ifstream in(timings_path(path));
  if (!in) return flexbuffers::Map::EmptyMap();
  std::stringstream text;
  text << in.rdbuf();
  flatbuffers::Parser parser;
  flexbuffers::Builder fbb;
  if (!parser.ParseFlexBuffer(text.str().c_str(), nullptr, &fbb)) return flexbuffers::Map::EmptyMap();
  *storage = fbb.GetBuffer();
  const auto root = flexbuffers::GetRoot(*storage);
  return root.IsMap() && root.AsMap()["materials"].IsMap() ? root.AsMap()["materials"].AsMap() : flexbuffers::Map::EmptyMap();
}

// A measured table as the file stores it, and how many materials sample it.
struct TableFigures {
  bool half = false, compressed = false;
  std::uint64_t stored_bytes = 0, raw_bytes = 0;
  std::vector<std::string> materials;
};

std::vector<TableFigures> table_figures(const std::string& path) {
  const compiler::StoredLibrary stored = compiler::read_baked_file(path);
  std::vector<TableFigures> out;
  for (const compiler::TableSection& t : stored.tables) out.push_back({t.key.half, t.compressed, t.size, t.raw_size, {}});
  for (const compiler::MaterialSection& s : stored.sections)
    for (std::size_t k = 0; k < stored.tables.size(); ++k)
      if (s.table && *s.table == stored.tables[k].key) out[k].materials.push_back(s.name);
  return out;
}

MaterialFigures figures(const Library& lib, std::size_t index, const flexbuffers::Map& timings) {
  const Material& m = lib.material(index);
  const fb::MaterialData* d = flatbuffers::GetRoot<fb::MaterialData>(m.section_data());
  MaterialFigures f;
  f.name = std::string(m.name());
  f.model = fb::EnumNameModel(d->model());
  f.theta_slices = m.theta_slices();
  f.phi_slices = m.phi_slices();
  f.stored_bytes = lib.stored_section_size(index);
  f.raw_bytes = m.section_size();
  f.hash = m.content_hash();
  f.evaluations = d->evaluations();
  f.albedo_min = std::numeric_limits<double>::infinity();
  const double n_max = d->settings()->n_max();
  for (std::size_t i = 0; i < m.slice_count(); ++i) {
    const SliceInfo s = m.slice_info(i);
    f.nodes += s.node_count;
    f.leaves += s.leaf_count;
    const double trials = s.integral > 0 ? s.envelope / s.integral : 0;
    f.mean_trials += trials / double(m.slice_count());
    f.max_trials = std::max(f.max_trials, trials);
    f.slices_over_n_max += trials > n_max;
    f.albedo_min = std::min(f.albedo_min, s.integral);
    f.albedo_max = std::max(f.albedo_max, s.integral);
  }
  const auto t = timings[f.name.c_str()];
  if (t.IsNumeric()) f.bake_seconds = t.AsDouble();
  return f;
}

void print_table(const std::vector<MaterialFigures>& all) {
  std::printf("%-24s %-14s %9s %8s %8s %10s %10s %7s %7s %17s %6s %9s\n", "material", "model", "slices", "nodes", "leaves",
              "bytes", "raw bytes", "trials", "max", "albedo", ">n_max", "bake s");
  for (const auto& f : all) {
    char slices[32], bake[32];
    std::snprintf(slices, sizeof slices, "%dx%d", f.theta_slices, f.phi_slices);
    if (f.bake_seconds >= 0) std::snprintf(bake, sizeof bake, "%.3f", f.bake_seconds);
    else std::snprintf(bake, sizeof bake, "-");
    std::printf("%-24s %-14s %9s %8zu %8zu %10zu %10zu %7.3f %7.3f %8.4f..%-7.4f %6d %9s\n", f.name.c_str(), f.model.c_str(), slices,
                f.nodes, f.leaves, f.stored_bytes, f.raw_bytes, f.mean_trials, f.max_trials, f.albedo_min, f.albedo_max,
                f.slices_over_n_max, bake);
  }
}

void print_tables(const std::vector<TableFigures>& tables) {
  if (tables.empty()) return;
  std::printf("\n%-14s %-9s %-11s %10s %10s %s\n", "measured table", "precision", "compression", "bytes", "raw bytes", "materials");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const TableFigures& t = tables[k];
    std::string names;
    for (const std::string& n : t.materials) names += (names.empty() ? "" : ", ") + n;
    std::printf("%-14zu %-9s %-11s %10llu %10llu %s\n", k, t.half ? "half" : "float", t.compressed ? "zstd" : "none",
                static_cast<unsigned long long>(t.stored_bytes), static_cast<unsigned long long>(t.raw_bytes), names.c_str());
  }
}

void print_json(const std::vector<MaterialFigures>& all, const std::vector<TableFigures>& tables, std::size_t file_size) {
  std::printf("{\n  \"file_bytes\": %zu,\n  \"materials\": [", file_size);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& f = all[i];
    std::printf("%s\n    {\"name\": %s, \"model\": %s, \"theta_slices\": %d, \"phi_slices\": %d, \"nodes\": %zu, \"leaves\": %zu, "
                "\"bytes\": %zu, \"raw_bytes\": %zu, \"mean_trials\": %.6g, \"max_trials\": %.6g, \"albedo_min\": %.6g, "
                "\"albedo_max\": %.6g, \"slices_over_n_max\": %d, \"evaluations\": %llu, \"content_hash\": \"%016llx\", "
                "\"bake_seconds\": ",
                i ? "," : "", json_string(f.name).c_str(), json_string(f.model).c_str(), f.theta_slices, f.phi_slices, f.nodes,
                f.leaves, f.stored_bytes, f.raw_bytes, f.mean_trials, f.max_trials, f.albedo_min, f.albedo_max,
                f.slices_over_n_max, static_cast<unsigned long long>(f.evaluations), static_cast<unsigned long long>(f.hash));
    if (f.bake_seconds >= 0) std::printf("%.6g}", f.bake_seconds);
    else std::printf("null}");
  }
  std::printf("\n  ],\n  \"measured_tables\": [");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const TableFigures& t = tables[k];
    std::string names;
    for (const std::string& n : t.materials) names += (names.empty() ? "" : ", ") + json_string(n);
    std::printf("%s\n    {\"precision\": \"%s\", \"compression\": \"%s\", \"bytes\": %llu, \"raw_bytes\": %llu, \"materials\": [%s]}",
                k ? "," : "", t.half ? "half" : "float", t.compressed ? "zstd" : "none", static_cast<unsigned long long>(t.stored_bytes),
                static_cast<unsigned long long>(t.raw_bytes), names.c_str());
  }
  std::printf("%s]\n}\n", tables.empty() ? "" : "\n  ");
}

}  // namespace

int run_inspect(const InspectArgs& args) {
  Library lib;
  std::string error;
  if (!lib.open(args.file, &error)) throw std::runtime_error(error);
  std::vector<std::uint8_t> storage;
  const auto timings = read_timings(args.file, &storage);
  std::vector<MaterialFigures> all;
  for (std::size_t i = 0; i < lib.size(); ++i) all.push_back(figures(lib, i, timings));
  const std::vector<TableFigures> tables = table_figures(args.file);
  if (args.json) {
    print_json(all, tables, lib.file_size());
  } else {
    print_table(all);
    print_tables(tables);
  }
  return 0;
}

}  // namespace brdfbake::cli
