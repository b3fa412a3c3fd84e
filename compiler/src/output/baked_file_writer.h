// Serialises baked materials into the FlatBuffers layout of schema/baked_library.fbs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfbake/compiler/material_library.h"
#include "cache/bake_key.h"
#include "tree/quadtree_builder.h"

namespace brdfbake::compiler {

struct MaterialSection {
  std::string name;
  ModelId model = ModelId::lambert;
  std::uint64_t content_hash = 0;
  bool compressed = false;
  std::uint64_t raw_size = 0;
  BakeKey key;                      // bake_key() of the material it was baked from
  std::vector<std::uint8_t> bytes;  // as stored in the file; empty once spilled
  // Parked in a SectionSpill (output/section_spill.h): its size, checksum and place there.
  bool spilled = false;
  std::uint64_t size = 0, checksum = 0, spill_offset = 0;
};

class SectionSpill;

// The MaterialData buffer of one material, compressed with zstd when that saves over 10 %.
MaterialSection serialize_material(const MaterialSpec& spec, const std::vector<BuiltSlice>& slices, std::uint64_t evaluations);

// Hash of everything that determines a material's bake (for caches and diffs).
std::uint64_t content_hash(const MaterialSpec& spec);

// Writes the library (sections sorted by name, recorded as `generator`) to `path` atomically:
// a temporary file in the same folder, then rename. The bytes are a function of the sections
// alone, wherever they are held: in memory, or parked in `spill`, whose bytes go straight from
// it to the file. Throws std::runtime_error naming the path on failure.
void write_library_file(const std::string& path, std::vector<MaterialSection> sections, const SectionSpill* spill = nullptr,
                        const std::string& generator = generator_id());

}  // namespace brdfbake::compiler
