// Reader of MERL's binary BRDF files (Matusik et al. 2003), as MERL's BRDFRead.cpp reads them:
// three int32 dimensions (90, 90, 180), then 3 × 1 458 000 little-endian float64, planar R, G, B.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace brdfbake::compiler {

inline constexpr std::uint64_t kMerlFileBytes = 12 + 3ull * 90 * 90 * 180 * 8;  // 34 992 012

// Loads `path` into 3 planar float channels scaled by the reader's factors (1/1500,
// 1.15/1500, 1.66/1500); negative (unmeasured) entries become 0. Throws InputError (prefixed
// with `label`) on a missing file, a wrong size or dimensions, or a NaN/Inf entry.
std::vector<float> read_merl_file(const std::string& path, const std::string& label);

// The IEEE 754 binary16 number nearest to f (ties to even), for finite f in [0, 65504]; 0x7c00
// (infinity) above. models::half_to_float (runtime/include/brdfbake/models/merl.h) inverts it.
std::uint16_t float_to_half(float f);

// Rounds every value of a loaded table to its nearest half-precision number (measured_precision
// half), so that the bake samples exactly the lookup the file will hold. Throws InputError
// (prefixed with `label`, naming `path` and the entry) for a value above 65504, the largest half.
void round_table_to_half(std::vector<float>* rgb, const std::string& path, const std::string& label);

// Writes a table (3 planar channels of unscaled values) in the MERL layout; for tests and tools.
void write_merl_file(const std::string& path, const std::vector<double>& unscaled_rgb);

}  // namespace brdfbake::compiler
