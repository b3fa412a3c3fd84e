// What decides a baked material's bytes, hashed: an incremental bake reuses a stored section
// only where its key equals the key of the material it would bake now.
#pragma once

#include <cstdint>
#include <string>

#include "brdfbake/compiler/material_library.h"

namespace brdfbake::compiler {

struct BakeKey {
  std::uint64_t lo = 0, hi = 0;
  bool operator==(const BakeKey& o) const { return lo == o.lo && hi == o.hi; }
  bool operator!=(const BakeKey& o) const { return !(*this == o); }
};

// The generator a baked file records: brdfbake's version and the hash of the sources that bake
// (cmake/bake_source_hash.cmake). Files of another generator are never reused or merged with.
const std::string& generator_id();

// XXH3-128 of the generator, the format version, the material as the library gives it (name,
// model, parameters with their defaults marked, coefficients), its bake settings and azimuths,
// and its measured table's values, by their digest (so the file's bytes count, not its path or time stamp;
// the path as written in the library is a parameter, stored in the section, and counts too).
BakeKey bake_key(const MaterialSpec& spec);

}  // namespace brdfbake::compiler
