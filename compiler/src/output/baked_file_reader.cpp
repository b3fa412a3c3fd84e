#include "output/baked_file_reader.h"

#include <fstream>
#include <iterator>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/checksums.h"
#include "brdfbake/runtime.h"

namespace brdfbake::compiler {

StoredLibrary read_baked_file(const std::string& path) {
  // The runtime's lazy open checks the header, the FlatBuffers structure, the format version
  // and the directory's checksum; each section's checksum is checked below. Sections are not
  // inflated: a damaged one fails its checksum, and whatever file they end up in is checked
  // whole when the runtime opens it.
  {
    Library check;
    std::string error;
    OpenOptions lazy;
    lazy.lazy = true;
    if (!check.open(path, &error, lazy)) throw InputError(error);
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  if (!in.good() && !in.eof()) throw InputError(path + ": cannot read");
  if (!fb::VerifySizePrefixedLibraryBuffer(verifier)) throw InputError(path + ": changed while it was read");
  const fb::Library* lib = fb::GetSizePrefixedLibrary(bytes.data());
  StoredLibrary out;
  out.format_version = lib->format_version();
  out.generator = lib->generator() ? lib->generator()->str() : std::string();
  for (const fb::MaterialEntry* e : *lib->materials()) {
    MaterialSection s;
    s.name = e->name()->str();
    s.model = static_cast<ModelId>(e->model());
    s.content_hash = e->content_hash();
    s.compressed = e->compression() == fb::Compression::zstd;
    s.raw_size = e->raw_size();
    if (e->bake_key() != nullptr) s.key = {e->bake_key()->lo(), e->bake_key()->hi()};
    s.bytes.assign(e->section()->begin(), e->section()->end());
    if (fb::section_checksum(s.bytes.data(), s.bytes.size()) != e->section_checksum())
      throw InputError(path + ": material '" + s.name + "': section checksum mismatch: the section is damaged");
    out.sections.push_back(std::move(s));
  }
  return out;
}

}  // namespace brdfbake::compiler
