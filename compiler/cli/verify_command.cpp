// `brdfbake verify FILE`: the whole file checked as the runtime checks what it loads (the
// directory's, every section's and every measured table's checksum, the FlatBuffers verifier,
// every tree, rectangle, bound, size and table value). Exit 0 when sound; otherwise the error,
// naming the file and the material.
#include <cstdio>
#include <stdexcept>

#include "brdfbake/runtime.h"
#include "commands.h"

namespace brdfbake::cli {

int run_verify(const VerifyArgs& args) {
  Library lib;
  std::string error;
  if (!lib.open(args.file, &error)) throw std::runtime_error(error);
  std::printf("%s: sound (%zu materials, %zu bytes, format version %u)\n", args.file.c_str(), lib.size(), lib.file_size(),
              unsigned(kFormatVersion));
  return 0;
}

}  // namespace brdfbake::cli
