// Small deterministic generators: PCG32 and a 64-bit mix, used by the runtime for the trials
// after the first and by tools and tests for reproducible runs.
#pragma once

#include <cstdint>
#include <cstring>

namespace brdfbake::detail {

// SplitMix64 finaliser: a good 64-bit mix, used to turn inputs into seeds.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// PCG32 (O'Neill 2014): 64-bit state, 32-bit output, period 2^64 per stream.
class Pcg32 {
 public:
  explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 0x14057b7ef767814full) noexcept
      : state_(0), inc_((stream << 1u) | 1u) {
    next_u32();
    state_ += seed;
    next_u32();
  }
  std::uint32_t next_u32() noexcept {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, 1) with 32 random bits.
  double next_double() noexcept { return next_u32() * (1.0 / 4294967296.0); }
  double operator()() noexcept { return next_double(); }

 private:
  std::uint64_t state_, inc_;
};

}  // namespace brdfbake::detail
