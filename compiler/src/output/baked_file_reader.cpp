#include "output/baked_file_reader.h"

#include <stdexcept>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/file_layout.h"
#include "brdfbake/runtime.h"

namespace brdfbake::compiler {
namespace {

// The size-prefixed directory at the start of `file` (at `path`).
std::vector<std::uint8_t> read_directory(const std::string& path, const StoredFile& file) {
  constexpr std::uint64_t kPrefix = sizeof(flatbuffers::uoffset_t);
  std::vector<std::uint8_t> bytes(kPrefix);
  if (file.size() < kPrefix) throw InputError(path + ": changed while it was read");
  file.read_bytes(0, kPrefix, bytes.data());
  const std::uint64_t size = flatbuffers::GetPrefixedSize(bytes.data()) + kPrefix;
  if (size > file.size()) throw InputError(path + ": changed while it was read");
  bytes.resize(std::size_t(size));
  file.read_bytes(kPrefix, size - kPrefix, bytes.data() + kPrefix);
  return bytes;
}

}  // namespace

StoredLibrary read_baked_file(const std::string& path) {
  // The runtime's lazy open checks the header, the FlatBuffers structure, the format version,
  // the directory's checksum, that every section and table lies in the file and that every
  // material names a table there or none; each part's checksum is checked below. Parts are not
  // inflated: a damaged one fails its checksum, and whatever file they end up in is checked
  // whole when the runtime opens it.
  {
    Library check;
    std::string error;
    OpenOptions lazy;
    lazy.lazy = true;
    if (!check.open(path, &error, lazy)) throw InputError(error);
  }
  StoredLibrary out;
  std::vector<std::uint8_t> directory;
  try {
    out.file = std::make_unique<StoredFile>(path);
    directory = read_directory(path, *out.file);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const std::uint64_t file_size = out.file->size();
  flatbuffers::Verifier verifier(directory.data(), directory.size());
  if (!fb::VerifySizePrefixedLibraryBuffer(verifier)) throw InputError(path + ": changed while it was read");
  const fb::Library* lib = fb::GetSizePrefixedLibrary(directory.data());
  const std::uint64_t area_start = fb::section_area_start(directory.size());
  if (area_start > file_size || lib->sections_size() != file_size - area_start || lib->materials() == nullptr)
    throw InputError(path + ": changed while it was read");
  out.format_version = lib->format_version();
  out.generator = lib->generator() ? lib->generator()->str() : std::string();
  // Where a part's bytes are, once their checksum is found to be the directory's.
  auto locate = [&](std::uint64_t offset, std::uint64_t size, std::uint64_t checksum, const std::string& what, StoredBytes* s) {
    if (offset > lib->sections_size() || size > lib->sections_size() - offset) throw InputError(path + ": changed while it was read");
    s->store = out.file.get();
    s->store_offset = area_start + offset;
    s->size = size;
    s->checksum = checksum;
    std::uint64_t found = 0;
    try {
      found = out.file->checksum(s->store_offset, s->size);
    } catch (const std::runtime_error&) {
      throw InputError(path + ": " + what + ": cannot read its section");
    }
    if (found != s->checksum) throw InputError(path + ": " + what + ": section checksum mismatch: the section is damaged");
  };
  if (lib->tables() != nullptr)
    for (flatbuffers::uoffset_t k = 0; k < lib->tables()->size(); ++k) {
      const fb::MeasuredTable* t = lib->tables()->Get(k);
      TableSection s;
      if (t->digest() != nullptr) s.key.digest = {t->digest()->lo(), t->digest()->hi()};
      s.key.half = t->half();
      s.compressed = t->compression() == fb::Compression::zstd;
      s.raw_size = t->raw_size();
      locate(t->section_offset(), t->section_size(), t->section_checksum(), "measured table " + std::to_string(k), &s);
      out.tables.push_back(std::move(s));
    }
  for (const fb::MaterialEntry* e : *lib->materials()) {
    MaterialSection s;
    s.name = e->name() ? e->name()->str() : std::string();
    s.model = static_cast<ModelId>(e->model());
    s.content_hash = e->content_hash();
    s.compressed = e->compression() == fb::Compression::zstd;
    s.raw_size = e->raw_size();
    if (e->bake_key() != nullptr) s.key = {e->bake_key()->lo(), e->bake_key()->hi()};
    if (e->measured_table() >= 0) {  // the runtime's open checked it is in range
      if (std::size_t(e->measured_table()) >= out.tables.size()) throw InputError(path + ": changed while it was read");
      s.table = out.tables[std::size_t(e->measured_table())].key;
    }
    locate(e->section_offset(), e->section_size(), e->section_checksum(), "material '" + s.name + "'", &s);
    out.sections.push_back(std::move(s));
  }
  return out;
}

}  // namespace brdfbake::compiler
