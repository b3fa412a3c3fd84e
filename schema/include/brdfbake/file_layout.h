// Where the parts of a baked file lie (format 7; schema/baked_library.fbs): the size-prefixed
// directory from byte 0, then the section area from the first multiple of 16 after it, each
// section at a multiple of 16 from the area's start. The writer and the runtime both place
// bytes by these, so they agree by construction.
#pragma once

#include <cstdint>

namespace brdfbake::fb {

inline constexpr std::uint64_t kSectionAlignment = 16;  // a raw section is read in place

// `bytes` rounded up to a multiple of kSectionAlignment.
constexpr std::uint64_t align_section(std::uint64_t bytes) { return (bytes + kSectionAlignment - 1) & ~(kSectionAlignment - 1); }

// Start of the section area of a file whose directory takes `directory_bytes` (prefix included).
constexpr std::uint64_t section_area_start(std::uint64_t directory_bytes) { return align_section(directory_bytes); }

}  // namespace brdfbake::fb
