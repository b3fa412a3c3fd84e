#include "measured_table.h"

#include <zstd.h>

#include <cmath>
#include <vector>

#include "brdfbake/checksums.h"
#include "brdfbake/table_planes.h"

namespace brdfbake::detail {
namespace {

constexpr std::size_t kValues = 3 * models::kMerlChannelSize;

// Inflates the zstd frame `stored` (`size` bytes) of byte planes into the `width`-byte values
// of `values`, a piece of the stream at a time. Returns "" or the problem.
std::string inflate_planes(const std::uint8_t* stored, std::size_t size, std::size_t width, std::uint8_t* values) {
  const unsigned long long frame = ZSTD_getFrameContentSize(stored, size);
  if (frame != kValues * width) return "compressed table does not declare the promised size";
  std::unique_ptr<ZSTD_DStream, std::size_t (*)(ZSTD_DStream*)> stream(ZSTD_createDStream(), ZSTD_freeDStream);
  if (!stream) throw std::bad_alloc();
  std::vector<std::uint8_t> piece(ZSTD_DStreamOutSize());
  fb::PlaneRestorer restorer(values, kValues, width);
  ZSTD_inBuffer in{stored, size, 0};
  std::size_t left = 1;  // what ZSTD_decompressStream says remains of the frame; 0 once it ends
  while (left != 0) {
    ZSTD_outBuffer out{piece.data(), piece.size(), 0};
    const std::size_t before = in.pos;
    left = ZSTD_decompressStream(stream.get(), &out, &in);
    if (ZSTD_isError(left)) return "compressed table is corrupt";
    if (!restorer.take(piece.data(), out.pos)) return "compressed table inflates past its size";
    if (left != 0 && out.pos == 0 && in.pos == before) return "compressed table is cut short";
  }
  if (in.pos != size || !restorer.complete()) return "compressed table does not end where its section does";
  return {};
}

// The first value that is negative, NaN or infinite, or kValues.
std::size_t first_invalid(const models::Merl& t) {
  for (std::size_t i = 0; i < kValues; ++i) {
    if (t.rgb_half != nullptr) {  // sign bit clear, exponent field below 31
      if ((t.rgb_half[i] & 0x8000u) != 0 || (t.rgb_half[i] & 0x7c00u) == 0x7c00u) return i;
    } else if (!(t.rgb[i] >= 0 && std::isfinite(t.rgb[i]))) {
      return i;
    }
  }
  return kValues;
}

}  // namespace

std::string load_measured_table(const fb::MeasuredTable& entry, const std::uint8_t* stored, const MappedFile& file,
                                std::unique_ptr<std::uint64_t[]>* inflated, models::Merl* out) {
  const std::size_t size = static_cast<std::size_t>(entry.section_size());
  if (fb::section_checksum(stored, size) != entry.section_checksum()) return "section checksum mismatch: the table is damaged";
  const std::size_t width = entry.half() ? sizeof(std::uint16_t) : sizeof(float);
  if (entry.raw_size() != kValues * width) return "table size does not match a complete table";
  const std::uint8_t* values = stored;
  if (entry.compression() == fb::Compression::zstd) {
    auto buffer = std::unique_ptr<std::uint64_t[]>(new std::uint64_t[(kValues * width + 7) / 8]);
    const std::string problem = inflate_planes(stored, size, width, reinterpret_cast<std::uint8_t*>(buffer.get()));
    if (!problem.empty()) return problem;
    file.release(stored, size);  // read once: its pages need not stay resident
    values = reinterpret_cast<const std::uint8_t*>(buffer.get());
    *inflated = std::move(buffer);
  } else if (entry.compression() != fb::Compression::none) {
    return "unknown compression";
  } else if (size != entry.raw_size()) {
    return "table size does not match the directory";
  }
  if (reinterpret_cast<std::uintptr_t>(values) % 8 != 0) return "table is misaligned";
  models::Merl table;
  if (entry.half()) table.rgb_half = reinterpret_cast<const std::uint16_t*>(values);
  else table.rgb = reinterpret_cast<const float*>(values);
  const std::size_t bad = first_invalid(table);
  if (bad != kValues) return std::string("has a negative or non-finite value at index ") + std::to_string(bad);
  *out = table;
  return {};
}

}  // namespace brdfbake::detail
