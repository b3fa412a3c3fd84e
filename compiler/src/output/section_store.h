// Files that hold finished sections until the output is written, read back by offset: the
// bake's spill, where each material's section is parked as it finishes, and an earlier baked
// file, whose unchanged sections an incremental bake or a merge carries over. The writer streams
// every section from where it waits, so a bake holds the directory and the materials in
// flight, not the library's bytes.
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace brdfbake::compiler {

struct StoredBytes;

class SectionStore {
 public:
  // Takes `file`, open for reading at least; `path` names it in errors.
  SectionStore(std::FILE* file, std::string path);
  virtual ~SectionStore();
  SectionStore(const SectionStore&) = delete;
  SectionStore& operator=(const SectionStore&) = delete;

  // Appends `size` bytes at `offset` to `out` (thread-safe). Throws std::runtime_error naming
  // the store when they cannot be read or written.
  void copy_to(std::FILE* out, std::uint64_t offset, std::uint64_t size) const;
  // Copies `size` bytes at `offset` to `out` (thread-safe); throws as copy_to does.
  void read_bytes(std::uint64_t offset, std::uint64_t size, std::uint8_t* out) const;
  // fb::section_checksum of `size` bytes at `offset`, read in pieces (thread-safe). Throws
  // std::runtime_error naming the store when they cannot be read.
  std::uint64_t checksum(std::uint64_t offset, std::uint64_t size) const;

 protected:
  // Calls take(piece, n) on `size` bytes at `offset`, in order, under the lock.
  template <class Take>
  void read(std::uint64_t offset, std::uint64_t size, Take take) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  mutable std::mutex mutex_;
};

// An earlier baked file, opened for reading its sections. Throws std::runtime_error naming it
// when it cannot be opened.
class StoredFile : public SectionStore {
 public:
  explicit StoredFile(const std::string& path);
  std::uint64_t size() const { return size_; }  // as it was when opened

 private:
  std::uint64_t size_ = 0;
};

// The bake's spill: an unlinked temporary file beside the output, so that nothing is left
// behind whatever happens.
class SectionSpill : public SectionStore {
 public:
  // Throws std::runtime_error naming the output when the spill cannot be made.
  explicit SectionSpill(const std::string& output);

  // Moves s->bytes to the spill (thread-safe): s keeps their size and checksum, and where
  // they are.
  void park(StoredBytes* s);

 private:
  std::uint64_t end_ = 0;
};

}  // namespace brdfbake::compiler
