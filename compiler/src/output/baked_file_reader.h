// Reads the materials of a baked file back as the sections they were written from, for an
// incremental bake (reuse) and for merging shards. A file is read only once the runtime's own
// checks pass for every material in it: no damaged section is ever carried into a new file.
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
// (and the material) when it cannot be read, is damaged, or fails the runtime's checks.
StoredLibrary read_baked_file(const std::string& path);

}  // namespace brdfbake::compiler
