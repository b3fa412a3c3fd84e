#include "output/baked_file_writer.h"

#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/checksums.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/file_layout.h"
#include "brdfbake/section_filter.h"
#include "brdfbake/runtime.h"
#include "image/evaluation_image.h"
#include "output/section_store.h"

namespace brdfbake::compiler {
namespace {

class Fnv1a64 {
 public:
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
  }
  template <class T>
  void add_value(const T& v) { add(&v, sizeof v); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

// On the example library level 6 is 7 % smaller than 3, 9 no smaller, and 19 6 % smaller for
// more than the bake's own time again (docs/performance.md).
// A measured table (megabytes of noisy floats) gets level 3.
int compression_level(std::size_t bytes) { return bytes > (4u << 20) ? 3 : 6; }

}  // namespace

std::uint64_t content_hash(const MaterialSpec& spec) {
  Fnv1a64 h;
  h.add_value(kFormatVersion);
  h.add_value(static_cast<std::uint8_t>(spec.model));
  for (double c : spec.coefficients) h.add_value(c);
  h.add_value(spec.settings.theta_slices);
  h.add_value(spec.settings.phi_slices);
  h.add_value(spec.settings.max_depth);
  h.add_value(spec.settings.n_max);
  h.add_value(spec.settings.merge_budget);
  h.add_value(spec.azimuths.count);
  h.add_value(spec.azimuths.symmetry.period);
  h.add_value(spec.azimuths.symmetry.mirror);
  h.add_value(spec.azimuths.symmetry.origin);
  h.add_value(static_cast<std::uint8_t>(spec.disk_map));
  h.add_value(spec.measured_digest);
  h.add_value(spec.measured_half);
  return h.value();
}

MaterialSection serialize_material(const MaterialSpec& spec, const std::vector<float>& measured, const std::vector<BuiltSlice>& slices,
                                   std::uint64_t evaluations) {
  // Sized for what it will hold (the trees, the measured table, ~100 bytes a slice around them):
  // grown by doubling instead, the builder copied a brushed Ward–Dür's 3.4 MB six times over.
  std::size_t expected = (1 << 16) + measured.size() * sizeof(float);
  for (const BuiltSlice& s : slices) expected += 128 + s.nodes.size() * sizeof(fb::Node) + s.leaves.size() * sizeof(fb::Leaf);
  flatbuffers::FlatBufferBuilder b(expected);
  std::vector<flatbuffers::Offset<fb::Slice>> slice_offsets;
  for (const BuiltSlice& s : slices) {
    const auto nodes = b.CreateVectorOfStructs(s.nodes);
    const auto leaves = b.CreateVectorOfStructs(s.leaves);
    slice_offsets.push_back(fb::CreateSlice(b, s.theta, s.phi, s.integral, s.envelope, nodes, leaves, s.half));
  }
  std::vector<flatbuffers::Offset<fb::Parameter>> params;
  for (const ParameterValue& p : spec.parameters)
    params.push_back(fb::CreateParameterDirect(b, p.name.c_str(), &p.values, p.text.empty() ? nullptr : p.text.c_str(), p.defaulted));
  const auto settings = fb::CreateBakeSettings(
      b, static_cast<std::uint16_t>(spec.settings.theta_slices), static_cast<std::uint16_t>(spec.azimuths.count),
      static_cast<float>(spec.azimuths.symmetry.period), static_cast<std::uint8_t>(spec.settings.max_depth),
      static_cast<float>(spec.settings.n_max), static_cast<std::uint16_t>(EvaluationImage::resolution_for(spec.settings.max_depth)),
      static_cast<fb::DiskMap>(spec.disk_map), spec.azimuths.symmetry.mirror, static_cast<float>(spec.azimuths.symmetry.origin));
  // A half-precision table was rounded when it was loaded: each value converts exactly.
  std::vector<std::uint16_t> halves;
  if (spec.measured_half)
    for (float v : measured) halves.push_back(float_to_half(v));
  const auto table = measured.empty() || spec.measured_half ? 0 : b.CreateVector(measured);
  const auto half_table = halves.empty() ? 0 : b.CreateVector(halves);
  const auto root = fb::CreateMaterialData(b, b.CreateString(spec.name), static_cast<fb::Model>(spec.model),
                                           b.CreateVector(spec.coefficients), b.CreateVector(params), settings,
                                           b.CreateVector(slice_offsets), table, evaluations, half_table);
  b.Finish(root);

  MaterialSection out;
  out.name = spec.name;
  out.model = spec.model;
  out.content_hash = content_hash(spec);
  out.key = bake_key(spec);
  out.raw_size = b.GetSize();
  std::vector<std::uint8_t> filtered(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
  fb::filter_section(flatbuffers::GetMutableRoot<fb::MaterialData>(filtered.data()), true);
  std::vector<std::uint8_t> packed(ZSTD_compressBound(filtered.size()));
  const std::size_t n = ZSTD_compress(packed.data(), packed.size(), filtered.data(), filtered.size(), compression_level(filtered.size()));
  if (!ZSTD_isError(n) && n < b.GetSize() * 9 / 10) {
    packed.resize(n);
    packed.shrink_to_fit();  // not the raw size's bound it was allocated with, for every material held
    out.bytes = std::move(packed);
    out.compressed = true;
  } else {
    out.bytes.assign(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
  }
  return out;
}

namespace {

// Where each section goes, from the section area's start: in order, each at the next multiple
// of fb::kSectionAlignment. Returns the area's size.
std::uint64_t lay_out(const std::vector<MaterialSection>& sections, std::vector<std::uint64_t>* offsets) {
  std::uint64_t at = 0;
  for (const MaterialSection& s : sections) {
    offsets->push_back(fb::align_section(at));
    at = offsets->back() + s.size;
  }
  return at;
}

// The size-prefixed directory of `sections`, laid out at `offsets` in an area of `area` bytes.
flatbuffers::DetachedBuffer build_directory(const std::vector<MaterialSection>& sections, const std::vector<std::uint64_t>& offsets,
                                            std::uint64_t area, const std::string& generator) {
  flatbuffers::FlatBufferBuilder b(1024 + sections.size() * 160);
  std::vector<flatbuffers::Offset<fb::MaterialEntry>> entries;
  fb::DirectoryChecksum directory(kFormatVersion, generator, area);
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const MaterialSection& s = sections[i];
    const fb::Hash128 key(s.key.lo, s.key.hi);
    const fb::Compression compression = s.compressed ? fb::Compression::zstd : fb::Compression::none;
    directory.add_entry(s.name, static_cast<fb::Model>(s.model), s.content_hash, compression, s.raw_size, offsets[i], s.size, s.checksum, &key);
    entries.push_back(fb::CreateMaterialEntry(b, b.CreateString(s.name), static_cast<fb::Model>(s.model), s.content_hash, compression,
                                              s.raw_size, &key, s.checksum, offsets[i], s.size));
  }
  const auto lib = fb::CreateLibrary(b, kFormatVersion, b.CreateString(generator), b.CreateVector(entries), directory.digest(), area);
  fb::FinishSizePrefixedLibraryBuffer(b, lib);  // the prefix tells a reader where the sections start
  return b.Release();
}

// Appends zeros to `f` up to `offset`, from `*at`, which it advances.
bool pad_to(std::FILE* f, std::uint64_t offset, std::uint64_t* at) {
  static const char zeros[fb::kSectionAlignment] = {};
  const std::size_t n = std::size_t(offset - *at);
  *at = offset;
  return std::fwrite(zeros, 1, n, f) == n;
}

// The directory, then each section from where it waits, released once written.
bool write_parts(std::FILE* f, const flatbuffers::DetachedBuffer& directory, std::vector<MaterialSection>* sections,
                 const std::vector<std::uint64_t>& offsets) {
  if (std::fwrite(directory.data(), 1, directory.size(), f) != directory.size()) return false;
  std::uint64_t at = directory.size();
  const std::uint64_t area_start = fb::section_area_start(directory.size());
  for (std::size_t i = 0; i < sections->size(); ++i) {
    MaterialSection& s = (*sections)[i];
    if (!pad_to(f, area_start + offsets[i], &at)) return false;
    if (s.store != nullptr) {
      s.store->copy_to(f, s.store_offset, s.size);
    } else if (std::fwrite(s.bytes.data(), 1, s.bytes.size(), f) != s.bytes.size()) {
      return false;
    }
    at += s.size;
    std::vector<std::uint8_t>().swap(s.bytes);
  }
  return true;
}

}  // namespace

void write_library_file(const std::string& path, std::vector<MaterialSection> sections, const std::string& generator) {
  std::sort(sections.begin(), sections.end(), [](const auto& a, const auto& c) { return a.name < c.name; });
  for (MaterialSection& s : sections) {
    if (s.store != nullptr) continue;
    s.size = s.bytes.size();
    s.checksum = fb::section_checksum(s.bytes.data(), s.bytes.size());
  }
  std::vector<std::uint64_t> offsets;
  const std::uint64_t area = lay_out(sections, &offsets);
  const flatbuffers::DetachedBuffer directory = build_directory(sections, offsets, area, generator);

  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
  bool written = false;
  try {
    written = write_parts(f, directory, &sections, offsets) && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + reason);
  }
}

}  // namespace brdfbake::compiler
