#include "output/section_store.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "brdfbake/checksums.h"
#include "output/baked_file_writer.h"

namespace brdfbake::compiler {

namespace {
constexpr std::size_t kPiece = std::size_t(1) << 20;  // bytes read at a time
}

SectionStore::SectionStore(std::FILE* file, std::string path) : path_(std::move(path)), file_(file) {}

SectionStore::~SectionStore() {
  if (file_ != nullptr) std::fclose(file_);
}

template <class Take>
void SectionStore::read(std::uint64_t offset, std::uint64_t size, Take take) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<char> piece(std::size_t(std::min<std::uint64_t>(size, kPiece)));
  if (std::fflush(file_) != 0 || ::fseeko(file_, off_t(offset), SEEK_SET) != 0)
    throw std::runtime_error(path_ + ": cannot read back a section: " + std::strerror(errno));
  while (size > 0) {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(size, piece.size()));
    if (std::fread(piece.data(), 1, n, file_) != n)
      throw std::runtime_error(path_ + ": cannot read back a section: " + (std::feof(file_) ? "the file is shorter" : std::strerror(errno)));
    take(piece.data(), n);
    size -= n;
  }
}

void SectionStore::copy_to(std::FILE* out, std::uint64_t offset, std::uint64_t size) const {
  read(offset, size, [&](const char* p, std::size_t n) {
    if (std::fwrite(p, 1, n, out) != n) throw std::runtime_error(path_ + ": cannot copy a section into the output: " + std::strerror(errno));
  });
}

void SectionStore::read_bytes(std::uint64_t offset, std::uint64_t size, std::uint8_t* out) const {
  read(offset, size, [&](const char* p, std::size_t n) {
    std::memcpy(out, p, n);
    out += n;
  });
}

std::uint64_t SectionStore::checksum(std::uint64_t offset, std::uint64_t size) const {
  XXH3_state_t state;
  XXH3_64bits_reset(&state);  // streamed, XXH3-64 gives what fb::section_checksum gives in one call
  read(offset, size, [&](const char* p, std::size_t n) { XXH3_64bits_update(&state, p, n); });
  return XXH3_64bits_digest(&state);
}

StoredFile::StoredFile(const std::string& path) : SectionStore(std::fopen(path.c_str(), "rb"), path) {
  struct stat st {};
  if (file_ == nullptr || ::fstat(::fileno(file_), &st) != 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  size_ = std::uint64_t(st.st_size);
}

SectionSpill::SectionSpill(const std::string& output) : SectionStore(nullptr, output + ".spill-" + std::to_string(::getpid())) {
  file_ = std::fopen(path_.c_str(), "w+b");
  if (file_ == nullptr) throw std::runtime_error(output + ": cannot create temporary file " + path_ + ": " + std::strerror(errno));
  ::unlink(path_.c_str());  // gone from the folder now; the space is freed when it is closed
}

void SectionSpill::park(StoredBytes* s) {
  s->size = s->bytes.size();
  s->checksum = fb::section_checksum(s->bytes.data(), s->bytes.size());
  std::lock_guard<std::mutex> lock(mutex_);
  if (::fseeko(file_, off_t(end_), SEEK_SET) != 0 || std::fwrite(s->bytes.data(), 1, s->bytes.size(), file_) != s->bytes.size())
    throw std::runtime_error(path_ + ": cannot write a finished section: " + std::strerror(errno));
  s->store = this;
  s->store_offset = end_;
  end_ += s->bytes.size();
  std::vector<std::uint8_t>().swap(s->bytes);
}

}  // namespace brdfbake::compiler
