// Reads the materials of a baked file back as the sections they were written from, for an
// incremental bake (reuse) and for merging shards. The directory passes the runtime's checks
// and every section its checksum before any is taken: no damaged section is carried into a new
// file. Sections stay in the file, read in pieces, so reading holds the directory alone.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "output/baked_file_writer.h"
#include "output/section_store.h"

namespace brdfbake::compiler {

struct StoredLibrary {
  std::uint32_t format_version = 0;
  std::string generator;                  // generator_id() of the bake that wrote it
  std::unique_ptr<StoredFile> file;       // the sections' store: keep it while they are used
  std::vector<MaterialSection> sections;  // in the file's order (by name), each in `file`
  std::vector<TableSection> tables;       // the measured tables they name, each in `file`
};

// The directory of `path` and where each section's and table's stored bytes are. Throws InputError naming
// the file (and the material) when it cannot be read or is damaged.
StoredLibrary read_baked_file(const std::string& path);

}  // namespace brdfbake::compiler
