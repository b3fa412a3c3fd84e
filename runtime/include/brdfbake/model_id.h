// The id of each model a baked file can hold. The values are those of the file format
// (brdfbake::fb::Model in schema/baked_library.fbs); runtime/src/library.cpp checks at compile
// time that the two agree, so a model added to one and not the other does not build.
#pragma once

#include <cstdint>

namespace brdfbake {

enum class ModelId : std::uint8_t {
  lambert = 0, lewis = 1, blinn = 2, ward = 3, cook_torrance = 4, merl = 5,
  ashikhmin_shirley = 6, beard_maxwell = 7, coupled = 8, htsg = 9, lafortune = 10, minnaert = 11,
  oren_nayar = 12, phong = 13, poulin_fournier = 14, schlick_single = 15, schlick_double = 16, strauss = 17
};
inline constexpr int kModelCount = 18;

}  // namespace brdfbake
