// Finished sections parked on disk until the file is written, so that a bake holds the
// materials in flight and the directory, not the library's compressed bytes. The spill is an
// unlinked temporary file beside the output: nothing is left behind, whatever happens.
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

#include "output/baked_file_writer.h"

namespace brdfbake::compiler {

class SectionSpill {
 public:
  // A spill beside `output`; throws std::runtime_error naming it when it cannot be made.
  explicit SectionSpill(const std::string& output);
  ~SectionSpill();
  SectionSpill(const SectionSpill&) = delete;
  SectionSpill& operator=(const SectionSpill&) = delete;

  // Moves s->bytes to the spill (thread-safe): s keeps its size, checksum and where they are.
  void park(MaterialSection* s);
  // Copies `size` bytes spilled at `offset` to `out`. Throws std::runtime_error on failure.
  void copy_to(std::FILE* out, std::uint64_t offset, std::uint64_t size) const;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t end_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace brdfbake::compiler
