// Serialises baked materials into the FlatBuffers layout of schema/baked_library.fbs.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"
#include "cache/bake_key.h"
#include "tree/quadtree_builder.h"

namespace brdfbake::compiler {

class SectionStore;  // output/section_store.h

// A section's bytes as the file stores them, wherever they wait: in `bytes`, or in `store`
// (the bake's spill, an earlier file) at `store_offset`, with their size and checksum.
struct StoredBytes {
  bool compressed = false;
  std::uint64_t raw_size = 0;
  std::vector<std::uint8_t> bytes;
  const SectionStore* store = nullptr;
  std::uint64_t store_offset = 0, size = 0, checksum = 0;
};

// Which measured table a material samples: materials with equal keys share one in the file.
struct TableKey {
  std::array<std::uint64_t, 2> digest{};  // MaterialSpec::measured_digest
  bool half = false;                      // MaterialSpec::measured_half
  bool operator==(const TableKey& o) const { return digest == o.digest && half == o.half; }
  bool operator<(const TableKey& o) const { return digest != o.digest ? digest < o.digest : half < o.half; }
};

struct MaterialSection : StoredBytes {
  std::string name;
  ModelId model = ModelId::lambert;
  std::uint64_t content_hash = 0;
  BakeKey key;                    // bake_key() of the material it was baked from
  std::optional<TableKey> table;  // merl: the measured table it samples
};

struct TableSection : StoredBytes {
  TableKey key;
};

// The MaterialData buffer of one material, compressed with zstd when that saves over 10 %.
// A merl material's table is not in it: `table` names it (serialize_table).
MaterialSection serialize_material(const MaterialSpec& spec, const std::vector<BuiltSlice>& slices, std::uint64_t evaluations);

// The measured table `values` of `spec` (MaterialSpec::measured_rgb's layout) as a table
// section: the values, or zstd of their byte planes when that saves over 10 %.
TableSection serialize_table(const MaterialSpec& spec, const std::vector<float>& values);

// FNV-1a 64 of what determines a material's bake (a measured table by its digest): the seed of
// its probes, stored in its entry.
std::uint64_t content_hash(const MaterialSpec& spec);

// Writes the library (sections sorted by name, recorded as `generator`) to `path` atomically:
// a temporary file in the same folder, then rename. `tables` must hold the table each section
// names, and may hold others and repeats: the file keeps each key once (the first given) and only
// those some section names, in the order the sections (by name) first name them. The bytes are
// a function of the sections and the kept tables alone, wherever they are held: in memory, or
// in a store, from which they are streamed (the writer holds only the directory). Throws
// std::runtime_error naming the path on failure, std::logic_error where a table is missing.
void write_library_file(const std::string& path, std::vector<MaterialSection> sections, std::vector<TableSection> tables = {},
                        const std::string& generator = generator_id());

}  // namespace brdfbake::compiler
