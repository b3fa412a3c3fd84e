// Reads the materials of a baked file back as the sections they were written from, for an
// incremental bake (reuse) and for merging shards. The directory passes the runtime's checks
// and every section its checksum before any is taken: no damaged section is carried into a new
// file. Sections are not inflated, so reading costs the file's bytes, not an opened library's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "output/baked_file_writer.h"

namespace brdfbake::compiler {

struct StoredLibrary {
  std::uint32_t format_version = 0;
  std::string generator;                 // generator_id() of the bake that wrote it
  std::vector<MaterialSection> sections;  // in the file's order (by name)
};

// The directory of `path` and every section's stored bytes. Throws InputError naming the file
// (and the material) when it cannot be read or is damaged.
StoredLibrary read_baked_file(const std::string& path);

}  // namespace brdfbake::compiler
