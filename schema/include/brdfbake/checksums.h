// The checksums a baked file carries (formats 6 and up): XXH3-64 of every section's stored bytes, in
// its directory entry, and XXH3-64 of the directory's values, in the Library table. The
// compiler computes them as it writes; the runtime checks the directory's at open and a
// section's before it inflates or reads it, so that no bit flipped anywhere in a file changes
// what the runtime returns without an error. Both sides feed the same values in the same order
// through DirectoryChecksum, so they agree by construction.
//
// Include with xxhash.h on the include path (Debian's libxxhash-dev); it is used header-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "brdfbake/baked_library_generated.h"

namespace brdfbake::fb {

inline std::uint64_t section_checksum(const std::uint8_t* bytes, std::size_t size) { return XXH3_64bits(bytes, size); }

// The directory's values, each framed by its size: the format version, the generator and the
// section area's size, then every entry's name, model, content hash, compression, sizes, place,
// section checksum, bake key and measured table, then every measured table's digest, precision,
// compression, sizes, place and checksum.
class DirectoryChecksum {
 public:
  DirectoryChecksum(std::uint32_t format_version, std::string_view generator, std::uint64_t sections_size) {
    XXH3_64bits_reset(&state_);
    value(format_version);
    text(generator);
    value(sections_size);
  }

  void add_entry(std::string_view name, Model model, std::uint64_t content_hash, Compression compression, std::uint64_t raw_size,
                 std::uint64_t section_offset, std::uint64_t section_size, std::uint64_t section_checksum, const Hash128* bake_key,
                 std::int32_t measured_table) {
    text(name);
    value(static_cast<std::uint8_t>(model));
    value(content_hash);
    value(static_cast<std::uint8_t>(compression));
    value(raw_size);
    value(section_offset);
    value(section_size);
    value(section_checksum);
    value(bake_key ? bake_key->lo() : 0);
    value(bake_key ? bake_key->hi() : 0);
    value(measured_table);
  }
  void add_table(const Hash128* digest, bool half, Compression compression, std::uint64_t raw_size, std::uint64_t section_offset,
                 std::uint64_t section_size, std::uint64_t section_checksum) {
    value(digest ? digest->lo() : 0);
    value(digest ? digest->hi() : 0);
    value(static_cast<std::uint8_t>(half));
    value(static_cast<std::uint8_t>(compression));
    value(raw_size);
    value(section_offset);
    value(section_size);
    value(section_checksum);
  }
  std::uint64_t digest() const { return XXH3_64bits_digest(&state_); }

 private:
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(std::string_view s) { bytes(s.data(), s.size()); }
  void bytes(const void* data, std::size_t n) {
    const std::uint64_t size = n;
    XXH3_64bits_update(&state_, &size, sizeof size);
    XXH3_64bits_update(&state_, data, n);
  }
  XXH3_state_t state_;  // on the stack: no allocation
};

}  // namespace brdfbake::fb
