// The calling process's resident set (Linux /proc/self/statm), file-backed mapped pages
// included: what the open and resident-memory benchmarks measure the growth of.
#pragma once

#include <unistd.h>

#include <fstream>

namespace brdfbake::tools {

inline double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return double(resident) * double(::sysconf(_SC_PAGESIZE));
}

}  // namespace brdfbake::tools
