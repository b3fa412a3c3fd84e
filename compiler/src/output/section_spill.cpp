#include "output/section_spill.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "brdfbake/checksums.h"

namespace brdfbake::compiler {

SectionSpill::SectionSpill(const std::string& output) : path_(output + ".spill-" + std::to_string(::getpid())) {
  file_ = std::fopen(path_.c_str(), "w+b");
  if (file_ == nullptr) throw std::runtime_error(output + ": cannot create temporary file " + path_ + ": " + std::strerror(errno));
  ::unlink(path_.c_str());  // gone from the folder now; the space is freed when it is closed
}

SectionSpill::~SectionSpill() { std::fclose(file_); }

void SectionSpill::park(MaterialSection* s) {
  s->size = s->bytes.size();
  s->checksum = fb::section_checksum(s->bytes.data(), s->bytes.size());
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::fseek(file_, long(end_), SEEK_SET) != 0 || std::fwrite(s->bytes.data(), 1, s->bytes.size(), file_) != s->bytes.size())
    throw std::runtime_error(path_ + ": cannot write a finished section: " + std::strerror(errno));
  s->spill_offset = end_;
  s->spilled = true;
  end_ += s->bytes.size();
  std::vector<std::uint8_t>().swap(s->bytes);
}

void SectionSpill::copy_to(std::FILE* out, std::uint64_t offset, std::uint64_t size) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<char> chunk(1 << 20);
  if (std::fflush(file_) != 0 || std::fseek(file_, long(offset), SEEK_SET) != 0)
    throw std::runtime_error(path_ + ": cannot read back a section: " + std::strerror(errno));
  while (size > 0) {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(size, chunk.size()));
    if (std::fread(chunk.data(), 1, n, file_) != n || std::fwrite(chunk.data(), 1, n, out) != n)
      throw std::runtime_error(path_ + ": cannot copy a section into the output: " + std::strerror(errno));
    size -= n;
  }
}

}  // namespace brdfbake::compiler
