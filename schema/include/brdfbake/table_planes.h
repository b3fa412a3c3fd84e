// The byte planes a compressed measured table is stored as (schema/baked_library.fbs,
// MeasuredTable): n values of `width` bytes become byte 0 of every value, then byte 1, and so
// on. Sign-and-exponent bytes and high mantissas are alike from bin to bin where low bytes are
// noise, so zstd finds the repeats (docs/performance.md). The compiler splits a table into
// planes before it compresses (and the section filter a tree's links and bounds: section_filter.h);
// the runtime restores a table's values from the inflated stream piece by piece, so it never
// holds the planes and the table at once.
#pragma once

#include <cstddef>
#include <cstdint>

namespace brdfbake::fb {

// planes[j · n + i] = values[i · width + j] for every value i < n and byte j < width.
inline void split_planes(const std::uint8_t* values, std::size_t n, std::size_t width, std::uint8_t* planes) {
  for (std::size_t j = 0; j < width; ++j)
    for (std::size_t i = 0; i < n; ++i) planes[j * n + i] = values[i * width + j];
}

// Puts plane bytes, taken in order in pieces of any size, back into their values.
class PlaneRestorer {
 public:
  PlaneRestorer(std::uint8_t* values, std::size_t n, std::size_t width) : values_(values), n_(n), width_(width) {}

  // Takes the next `size` plane bytes; returns false, taking none, when they would run past the
  // n · width the table holds.
  bool take(const std::uint8_t* bytes, std::size_t size) {
    if (size > n_ * width_ - taken_) return false;
    for (std::size_t k = 0; k < size; ++k) {
      values_[i_ * width_ + j_] = bytes[k];
      if (++i_ == n_) i_ = 0, ++j_;
    }
    taken_ += size;
    return true;
  }
  bool complete() const { return taken_ == n_ * width_; }

 private:
  std::uint8_t* values_;
  std::size_t n_, width_;
  std::size_t i_ = 0, j_ = 0, taken_ = 0;  // the next byte's value and plane; bytes so far
};

}  // namespace brdfbake::fb
