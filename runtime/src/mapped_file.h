// A read-only memory mapping of a whole file (POSIX).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace brdfbake::detail {

class MappedFile {
 public:
  MappedFile() = default;
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  // Maps `path`; on failure returns false with `error` set (the OS's reason).
  bool open(const std::string& path, std::string* error);
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  // Lets the OS drop the pages wholly inside [begin, begin + size) of the mapping from the
  // process's resident set (a compressed section once inflated); reading them again re-reads
  // the file. Thread-safe for disjoint ranges.
  void release(const std::uint8_t* begin, std::size_t size) const;

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace brdfbake::detail
