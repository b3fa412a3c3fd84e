// Serialises baked materials into the FlatBuffers layout of schema/baked_library.fbs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"
#include "cache/bake_key.h"
#include "tree/quadtree_builder.h"

namespace brdfbake::compiler {

class SectionStore;  // output/section_store.h

struct MaterialSection {
  std::string name;
  ModelId model = ModelId::lambert;
  std::uint64_t content_hash = 0;
  bool compressed = false;
  std::uint64_t raw_size = 0;
  BakeKey key;                      // bake_key() of the material it was baked from
  std::vector<std::uint8_t> bytes;  // as stored in the file, unless `store` holds them
  // Where the bytes wait instead (the bake's spill, an earlier file), with their size and checksum.
  const SectionStore* store = nullptr;
  std::uint64_t store_offset = 0, size = 0, checksum = 0;
};

// The MaterialData buffer of one material (`measured`: its measured table, if any), compressed
// with zstd when that saves over 10 %.
MaterialSection serialize_material(const MaterialSpec& spec, const std::vector<float>& measured, const std::vector<BuiltSlice>& slices,
                                   std::uint64_t evaluations);

// FNV-1a 64 of what determines a material's bake (a measured table by its digest): the seed of
// its probes, stored in its entry.
std::uint64_t content_hash(const MaterialSpec& spec);

// Writes the library (sections sorted by name, recorded as `generator`) to `path` atomically:
// a temporary file in the same folder, then rename. The bytes are a function of the sections
// alone, wherever they are held: in memory, or in a store, from which they are streamed (the
// writer holds only the directory). Throws std::runtime_error naming the path on failure.
void write_library_file(const std::string& path, std::vector<MaterialSection> sections, const std::string& generator = generator_id());

}  // namespace brdfbake::compiler
