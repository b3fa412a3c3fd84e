#include "output/baked_file_writer.h"

#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/checksums.h"
#include "brdfbake/compiler/merl_file.h"
#include "brdfbake/file_layout.h"
#include "brdfbake/section_filter.h"
#include "brdfbake/table_planes.h"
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

namespace {

// `raw`, compressed with zstd where that saves over 10 % (`filtered`: the bytes zstd is given,
// `raw` filtered, or null for `raw` itself), into out->bytes and out->compressed.
void store_compressed_if_it_pays(const std::uint8_t* raw, const std::uint8_t* filtered, std::size_t size, StoredBytes* out) {
  out->raw_size = size;
  std::vector<std::uint8_t> packed(ZSTD_compressBound(size));
  const std::size_t n = ZSTD_compress(packed.data(), packed.size(), filtered ? filtered : raw, size, compression_level(size));
  if (!ZSTD_isError(n) && n < size * 9 / 10) {
    packed.resize(n);
    packed.shrink_to_fit();  // not the raw size's bound it was allocated with, for every material held
    out->bytes = std::move(packed);
    out->compressed = true;
  } else {
    out->bytes.assign(raw, raw + size);
  }
}

}  // namespace

MaterialSection serialize_material(const MaterialSpec& spec, const std::vector<BuiltSlice>& slices, std::uint64_t evaluations) {
  // Sized for what it will hold (the trees, ~100 bytes a slice around them): grown by doubling
  // instead, the builder copied a brushed Ward–Dür's 3.4 MB six times over.
  std::size_t expected = 1 << 16;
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
  const auto name = b.CreateString(spec.name);
  const auto coefficients = b.CreateVector(spec.coefficients);
  const auto parameters = b.CreateVector(params);
  const auto slice_vector = b.CreateVector(slice_offsets);
  b.Finish(fb::CreateMaterialData(b, name, static_cast<fb::Model>(spec.model), coefficients, parameters, settings,
                                  slice_vector, evaluations));

  MaterialSection out;
  out.name = spec.name;
  out.model = spec.model;
  out.content_hash = content_hash(spec);
  out.key = bake_key(spec);
  if (spec.model == ModelId::merl) out.table = TableKey{spec.measured_digest, spec.measured_half};
  std::vector<std::uint8_t> filtered(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
  fb::filter_section(flatbuffers::GetMutableRoot<fb::MaterialData>(filtered.data()), true);
  store_compressed_if_it_pays(b.GetBufferPointer(), filtered.data(), b.GetSize(), &out);
  return out;
}

TableSection serialize_table(const MaterialSpec& spec, const std::vector<float>& values) {
  TableSection out;
  out.key = TableKey{spec.measured_digest, spec.measured_half};
  // A half-precision table was rounded when it was loaded: each value converts exactly.
  std::vector<std::uint8_t> raw;
  std::size_t width = sizeof(float);
  if (spec.measured_half) {
    width = sizeof(std::uint16_t);
    raw.resize(values.size() * width);
    for (std::size_t i = 0; i < values.size(); ++i) flatbuffers::WriteScalar<std::uint16_t>(&raw[i * width], float_to_half(values[i]));
  } else {
    raw.resize(values.size() * width);
    for (std::size_t i = 0; i < values.size(); ++i) flatbuffers::WriteScalar<float>(&raw[i * width], values[i]);
  }
  std::vector<std::uint8_t> planes(raw.size());
  fb::split_planes(raw.data(), values.size(), width, planes.data());
  store_compressed_if_it_pays(raw.data(), planes.data(), raw.size(), &out);
  return out;
}

namespace {

// A file's contents before it is written: the materials by name, then the tables they name,
// each once, and each part's offset from the section area's start.
struct FileParts {
  std::vector<MaterialSection> sections;
  std::vector<TableSection> tables;
  std::vector<std::int32_t> table_of;  // of each section: the index in `tables`, or -1
  std::vector<std::uint64_t> offsets;  // sections', then tables'
  std::uint64_t area = 0;
  std::vector<StoredBytes*> in_order() {
    std::vector<StoredBytes*> all;
    for (MaterialSection& s : sections) all.push_back(&s);
    for (TableSection& t : tables) all.push_back(&t);
    return all;
  }
};

// Sorts the sections, keeps the tables they name (the first of each key given) in the order
// they first name them, then places every part: in order, each at the next multiple of
// fb::kSectionAlignment.
FileParts lay_out(const std::string& path, std::vector<MaterialSection> sections, std::vector<TableSection> tables) {
  FileParts out;
  std::sort(sections.begin(), sections.end(), [](const auto& a, const auto& c) { return a.name < c.name; });
  std::map<TableKey, std::int32_t> index;
  for (const MaterialSection& s : sections) {
    out.table_of.push_back(-1);
    if (!s.table) continue;
    const auto [it, fresh] = index.emplace(*s.table, std::int32_t(out.tables.size()));
    out.table_of.back() = it->second;
    if (!fresh) continue;
    const auto given = std::find_if(tables.begin(), tables.end(), [&](const TableSection& t) { return t.key == *s.table; });
    if (given == tables.end()) throw std::logic_error(path + ": material '" + s.name + "' names a measured table it was not given");
    out.tables.push_back(std::move(*given));
  }
  out.sections = std::move(sections);
  std::uint64_t at = 0;
  for (StoredBytes* part : out.in_order()) {
    if (part->store == nullptr) {
      part->size = part->bytes.size();
      part->checksum = fb::section_checksum(part->bytes.data(), part->bytes.size());
    }
    out.offsets.push_back(fb::align_section(at));
    at = out.offsets.back() + part->size;
  }
  out.area = at;
  return out;
}

fb::Compression compression_of(const StoredBytes& s) { return s.compressed ? fb::Compression::zstd : fb::Compression::none; }

// The size-prefixed directory of `parts`.
flatbuffers::DetachedBuffer build_directory(const FileParts& parts, const std::string& generator) {
  flatbuffers::FlatBufferBuilder b(1024 + parts.sections.size() * 160);
  std::vector<flatbuffers::Offset<fb::MaterialEntry>> entries;
  std::vector<flatbuffers::Offset<fb::MeasuredTable>> tables;
  fb::DirectoryChecksum directory(kFormatVersion, generator, parts.area);
  for (std::size_t i = 0; i < parts.sections.size(); ++i) {
    const MaterialSection& s = parts.sections[i];
    const fb::Hash128 key(s.key.lo, s.key.hi);
    const std::uint64_t offset = parts.offsets[i];
    directory.add_entry(s.name, static_cast<fb::Model>(s.model), s.content_hash, compression_of(s), s.raw_size, offset, s.size, s.checksum,
                        &key, parts.table_of[i]);
    entries.push_back(fb::CreateMaterialEntry(b, b.CreateString(s.name), static_cast<fb::Model>(s.model), s.content_hash, compression_of(s),
                                              s.raw_size, &key, s.checksum, offset, s.size, parts.table_of[i]));
  }
  for (std::size_t k = 0; k < parts.tables.size(); ++k) {
    const TableSection& t = parts.tables[k];
    const fb::Hash128 digest(t.key.digest[0], t.key.digest[1]);
    const std::uint64_t offset = parts.offsets[parts.sections.size() + k];
    directory.add_table(&digest, t.key.half, compression_of(t), t.raw_size, offset, t.size, t.checksum);
    tables.push_back(fb::CreateMeasuredTable(b, &digest, t.key.half, compression_of(t), t.raw_size, t.checksum, offset, t.size));
  }
  const auto lib = fb::CreateLibrary(b, kFormatVersion, b.CreateString(generator), b.CreateVector(entries), directory.digest(), parts.area,
                                     b.CreateVector(tables));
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

// The directory, then each part from where it waits, released once written.
bool write_parts(std::FILE* f, const flatbuffers::DetachedBuffer& directory, FileParts* parts) {
  if (std::fwrite(directory.data(), 1, directory.size(), f) != directory.size()) return false;
  std::uint64_t at = directory.size();
  const std::uint64_t area_start = fb::section_area_start(directory.size());
  const std::vector<StoredBytes*> all = parts->in_order();
  for (std::size_t i = 0; i < all.size(); ++i) {
    StoredBytes& s = *all[i];
    if (!pad_to(f, area_start + parts->offsets[i], &at)) return false;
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

void write_library_file(const std::string& path, std::vector<MaterialSection> sections, std::vector<TableSection> tables,
                        const std::string& generator) {
  FileParts parts = lay_out(path, std::move(sections), std::move(tables));
  const flatbuffers::DetachedBuffer directory = build_directory(parts, generator);

  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
  bool written = false;
  try {
    written = write_parts(f, directory, &parts) && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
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
