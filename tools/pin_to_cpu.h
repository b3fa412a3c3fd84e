// Benchmarks run on one CPU: a machine's CPUs need not be equally fast (on this project's
// 2-vCPU machine one ran bakes 5–28 % slower than the other), and a process the scheduler
// moves between them mid-run measures a peer on one and brdfbake on the other. Linux only.
#pragma once

#include <string>

#if defined(__linux__)
#include <sched.h>
#endif

namespace brdfbake::tools {

// Pins the calling process to `cpu`, or to the CPU it runs on when cpu < 0. Returns the CPU
// pinned to, or −1 when it could not (not Linux, or no such CPU).
inline int pin_to_cpu(int cpu) {
#if defined(__linux__)
  if (cpu < 0) cpu = sched_getcpu();
  if (cpu < 0 || cpu >= CPU_SETSIZE) return -1;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0 ? cpu : -1;
#else
  (void)cpu;
  return -1;
#endif
}

// For a table's header: "pinned to CPU n", or that it is not.
inline std::string pinned_to(int cpu) { return cpu >= 0 ? "pinned to CPU " + std::to_string(cpu) : "not pinned to a CPU"; }

}  // namespace brdfbake::tools
